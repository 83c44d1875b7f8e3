// `mtp sysid --simulate`: ARX(2,1) from the simulated chirp as one JSON object.
#include <gtest/gtest.h>

#include "CliRun.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

using cli_test::Output;
using cli_test::runMtp;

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
