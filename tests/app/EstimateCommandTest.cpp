// `mtp estimate` as a child process: JSON Lines contract, input order, exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(MTP_CLI) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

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
  const CliRun r = run("estimate --setup " + (kData / "crosshair/setup.json").string() + " " + a + " " + b + " " + c + " " + missing);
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
  const CliRun r = run("estimate --method checker " + (kData / "checker/checker_000.png").string());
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
