// `mtp stats` as a child process: static resolution and displacement series of chapter 4.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  FILE* p = popen((std::string(MTP_CLI) + " " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::filesystem::path kSeries = std::filesystem::path(MTP_SHARED_DIR) / "data/estimation/series";

std::string twoDigits(int k) {
  const char b[3] = {static_cast<char>('0' + k / 10 % 10), static_cast<char>('0' + k % 10), 0};
  return std::string(b);
}

std::string frames(const std::string& prefix, int steps) {
  std::string s;
  for (int k = 0; k < steps; ++k)
    for (int j = 0; j < 5; ++j) {
      const std::filesystem::path f = kSeries / (prefix + twoDigits(k) + "_" + twoDigits(j) + ".png");
      s += " ";
      s += f.string();
    }
  return s;
}

TEST(StatsCommand, StaticSampleGivesSixSigmaAndNormalPlot) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const CliRun r = run("stats --setup " + (kSeries / "setup.json").string() + frames("x", 1));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], 5);
  for (const char* k : {"x_um", "y_um", "theta_rad"}) {
    ASSERT_TRUE(j.contains(k));
    EXPECT_NEAR(j[k]["r6"].get<double>(), 6 * j[k]["std"].get<double>(), 1e-12);
    EXPECT_TRUE(j[k].contains("normal_plot_r"));
  }
  EXPECT_LT(j["x_um"]["r6"].get<double>(), 2.0);  // dissertation: 0.93 µm
}

TEST(StatsCommand, DisplacementSeriesRegression) {
  if (!std::filesystem::exists(kSeries)) GTEST_SKIP() << "no shared data";
  const CliRun r = run("stats --series x --per-step 5" + frames("x", 10));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["steps"].size(), 10u);
  EXPECT_NEAR(j["slope"].get<double>(), 1.0, 0.005);
  EXPECT_GT(j["r"].get<double>(), 0.9999);
  EXPECT_LT(j["max_dev_um"].get<double>(), 1.0);
  EXPECT_EQ(j["step_um"], 98.0);
  EXPECT_EQ(run("stats --series x" + frames("x", 2)).status, 2);  // --per-step missing
}

}  // namespace
