// `mtp estimate` as a child process: JSON Lines contract, input order, exit codes.
#include <gtest/gtest.h>

#include "CliRun.h"

#include <filesystem>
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

}  // namespace
