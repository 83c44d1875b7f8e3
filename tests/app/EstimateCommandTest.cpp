// `mtp estimate` as a child process: JSON Lines contract, input order, exit codes.
#include <gtest/gtest.h>

#include "CliRun.h"

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

cli_test::Output run(const std::string& args) { return cli_test::runMtp(args, "2>/dev/null"); }

std::vector<nlohmann::json> lines(const std::string& s) {
  std::vector<nlohmann::json> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(nlohmann::json::parse(l));
  return v;
}

const std::filesystem::path kData = std::filesystem::path(MTP_SHARED_DIR) / "data/estimation";

TEST(EstimateCommand, PrintsOneObjectPerImageInInputOrder) {
  if (!std::filesystem::exists(kData)) GTEST_SKIP() << "no shared data";
  const auto a = (kData / "crosshair/crosshair_003.png").string(), b = (kData / "bad/black.png").string(),
             c = (kData / "crosshair/crosshair_001.png").string(), missing = std::string("/nonexistent/frame.png");
  const cli_test::Output r = run("estimate --setup " + (kData / "crosshair/setup.json").string() + " " + a + " " + b +
                                 " " + c + " " + missing);
  EXPECT_EQ(r.status, 0);
  const auto v = lines(r.out);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0]["file"], a);
  EXPECT_EQ(v[1]["file"], b);
  EXPECT_EQ(v[2]["file"], c);
  EXPECT_TRUE(v[0]["ok"].get<bool>());
  for (const char* k : {"x_px", "y_px", "theta_rad", "inv_magnification", "lcd_pitch_v_um", "x_um", "y_um", "time_ms"})
    EXPECT_TRUE(v[0].contains(k)) << k;
  EXPECT_TRUE(v[0]["theta_absolute"].get<bool>());
  EXPECT_TRUE(v[0]["quality"].contains("points_line1"));
  EXPECT_TRUE(v[0]["quality"].contains("converged"));
  EXPECT_FALSE(v[1]["ok"].get<bool>());
  EXPECT_EQ(v[1]["error"], "no_target");
  EXPECT_FALSE(v[1]["message"].get<std::string>().empty());
  EXPECT_EQ(v[3]["error"], "unreadable");
}

// cov_px is the (x, y, θ) covariance; sigma_um its image in LCD µm: the trace of the µm covariance is
// s²·(σ_x² + σ_y²) plus the θ lever arm s²·|p − c|²·σ_θ² (Cauchy–Schwarz bounds the cross term).
void expectUncertainty(const nlohmann::json& e, double pixelUm, double cu, double cv) {
  ASSERT_TRUE(e.contains("cov_px") && e.contains("sigma_um")) << e.dump();
  const auto& c = e["cov_px"];
  ASSERT_EQ(c.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(c[i].size(), 3u);
    EXPECT_GT(c[i][i].get<double>(), 0.0) << i;
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(c[i][j].get<double>(), c[j][i].get<double>());
  }
  const double sxx = c[0][0], syy = c[1][1], stt = c[2][2];
  EXPECT_LT(std::sqrt(sxx), 0.05);  // a clean frame: hundredths of a pixel at most
  EXPECT_DOUBLE_EQ(e["sigma_um"]["theta_rad"].get<double>(), std::sqrt(stt));
  const double s = pixelUm * e["inv_magnification"].get<double>();
  const double r = std::hypot(e["x_px"].get<double>() - cu, e["y_px"].get<double>() - cv);
  const double sx = e["sigma_um"]["x"], sy = e["sigma_um"]["y"];
  const double tr = sx * sx + sy * sy, lo = s * s * (sxx + syy), lever = s * s * r * r * stt;
  EXPECT_GE(tr, lo + lever - 2 * s * s * r * std::sqrt((sxx + syy) * stt) - 1e-12);
  EXPECT_LE(tr, lo + lever + 2 * s * s * r * std::sqrt((sxx + syy) * stt) + 1e-12);
}

TEST(EstimateCommand, ReportsTheFramesCovarianceAndSigmaInMicrometres) {
  if (!std::filesystem::exists(kData)) GTEST_SKIP() << "no shared data";
  const auto setup = kData / "crosshair/setup.json";
  std::ifstream in(setup);
  const nlohmann::json sj = nlohmann::json::parse(in);
  const double pixelUm = sj["camera"]["pixel_um"], w = sj["camera"]["width"], h = sj["camera"]["height"];
  for (const char* extra : {"", " --dissertation"}) {
    const cli_test::Output r = run(std::string("estimate") + extra + " --setup " + setup.string() + " " +
                                   (kData / "crosshair/crosshair_003.png").string());
    const auto v = lines(r.out);
    ASSERT_EQ(v.size(), 1u);
    ASSERT_TRUE(v[0]["ok"].get<bool>()) << v[0].dump();
    expectUncertainty(v[0], pixelUm, 0.5 * (w - 1), 0.5 * (h - 1));
  }
  const auto v = lines(run("estimate --method checker " + (kData / "checker/checker_000.png").string()).out);
  ASSERT_EQ(v.size(), 1u);
  ASSERT_TRUE(v[0]["ok"].get<bool>());
  expectUncertainty(v[0], 5.6, 319.5, 239.5);  // the built-in default camera
}

TEST(EstimateCommand, CheckerMethodAndUsageErrors) {
  if (!std::filesystem::exists(kData)) GTEST_SKIP() << "no shared data";
  const cli_test::Output r = run("estimate --method checker " + (kData / "checker/checker_000.png").string());
  EXPECT_EQ(r.status, 0);
  const auto v = lines(r.out);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(v[0]["ok"].get<bool>());
  EXPECT_FALSE(v[0]["theta_absolute"].get<bool>());
  EXPECT_EQ(run("estimate").status, 2);
  EXPECT_EQ(run("estimate --method circle x.png").status, 2);
  EXPECT_EQ(run("estimate --setup /nonexistent.json x.png").status, 2);
}

// The grid end to end: `mtp render` draws it from a pose's "pattern": "grid", `mtp estimate
// --method grid` finds the reference intersection the render's truth names, with its covariance.
TEST(EstimateCommand, GridMethodReadsARenderedGrid) {
  const auto dir = std::filesystem::temp_directory_path() / ("mtp-estimate-grid-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "p.json") << nlohmann::json{{"pattern", "grid"},    {"stripe_index", 1921},
                                                  {"row_index", 512},     {"theta_rad", -0.4},
                                                  {"offset_u_px", 12.25}, {"offset_v_px", -6.5},
                                                  {"gain_dn", 260},       {"seed", 4}}
                                       .dump();
  ASSERT_EQ(
      cli_test::runMtp("render --pose " + (dir / "p.json").string() + " --out " + (dir / "g.png").string()).status, 0);
  std::ifstream tin(dir / "g.json");
  const nlohmann::json truth = nlohmann::json::parse(tin);
  const auto v = lines(run("estimate --method grid " + (dir / "g.png").string()).out);
  ASSERT_EQ(v.size(), 1u);
  ASSERT_TRUE(v[0]["ok"].get<bool>()) << v[0].dump();
  EXPECT_NEAR(v[0]["x_px"].get<double>(), truth["x_px"].get<double>(), 0.01);
  EXPECT_NEAR(v[0]["y_px"].get<double>(), truth["y_px"].get<double>(), 0.01);
  EXPECT_NEAR(v[0]["theta_rad"].get<double>(), -0.4, 1e-4);
  EXPECT_TRUE(v[0]["theta_absolute"].get<bool>());
  expectUncertainty(v[0], 5.6, 319.5, 239.5);
  // A cross-hairs frame is no grid: refused, never a wrong ok.
  const auto c = lines(run("estimate --method grid " + (kData / "crosshair/crosshair_003.png").string()).out);
  if (std::filesystem::exists(kData)) {
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FALSE(c[0]["ok"].get<bool>()) << c[0].dump();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
