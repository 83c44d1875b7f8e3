// `mtp sysid --simulate`: ARX(2,1) from the simulated chirp as one JSON object.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Output {
  int status = -1;
  std::string out;
};

Output runMtp(const std::string& args) {
  Output o;
  const std::string cmd = std::string(MTP_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) o.out.append(buf.data(), n);
  const int st = pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

}  // namespace

TEST(SysidCommand, RecoversDefaultPlantWithoutFriction) {
  const Output o = runMtp("sysid --simulate --friction off --seed 3");
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_NEAR(j.at("a1").get<double>(), -1.91913, 0.01 * 1.91913);
  EXPECT_NEAR(j.at("a2").get<double>(), 0.919123, 0.01 * 0.919123);
  EXPECT_NEAR(j.at("b0").get<double>(), 0.000892098, 0.01 * 0.000892098);
  EXPECT_GE(j.at("fit_percent").get<double>(), 95.0);
}

TEST(SysidCommand, FrictionOnStillPrintsAModel) {
  const Output o = runMtp("sysid --simulate --friction on");
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_TRUE(std::isfinite(j.at("b0").get<double>()));
  EXPECT_EQ(j.at("friction"), "on");
}

TEST(SysidCommand, RejectsBadOptions) {
  EXPECT_EQ(runMtp("sysid").status, 2);
  const Output o = runMtp("sysid --simulate --friction maybe");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("--friction"), std::string::npos);
}
