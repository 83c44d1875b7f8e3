// `mtp margins`: one JSON object with the margins; usage errors exit 2 with a message.
#include <gtest/gtest.h>

#include "CliRun.h"

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

using cli_test::Output;
using cli_test::runMtp;

TEST(MarginsCommand, PrintsReferenceMarginsForDelayedPlant) {
  // Reference: tests/core/analysis/margins_reference.py (K = 0.01, T = 0.25 s).
  const Output o = runMtp("margins --num 38620 --den 1,88,0 --kp 0.01 --delay 0.25");
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_NEAR(j.at("gain_crossover_rad_s").get<double>(), 4.383202482, 1e-6);
  EXPECT_NEAR(j.at("phase_margin_deg").get<double>(), 24.36375353, 1e-5);
  EXPECT_NEAR(j.at("phase_crossover_rad_s").get<double>(), 6.010408551, 1e-6);
  EXPECT_NEAR(j.at("gain_margin_db").get<double>(), 2.751700238, 1e-5);
}

TEST(MarginsCommand, NullWhereThereIsNoPhaseCrossover) {
  const Output o = runMtp("margins --num 38620 --den 1,88,0");
  ASSERT_EQ(o.status, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_NEAR(j.at("phase_margin_deg").get<double>(), 25.20977124, 1e-5);
  EXPECT_TRUE(j.at("phase_crossover_rad_s").is_null());
  EXPECT_TRUE(j.at("gain_margin_db").is_null());
}

TEST(MarginsCommand, AnUnboundedDelayIsAUsageErrorNotAnEndlessScan) {
  Output o = runMtp("margins --num 1 --den 1,1 --delay 1e50");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("the delay must be in [0, 1000] s, got 1e+50 s"), std::string::npos) << o.out;
  o = runMtp("margins --num 1 --den 1,1 --delay -1");
  EXPECT_EQ(o.status, 2);
  o = runMtp("margins --num 38620 --den 1,88,0 --kp 0.01 --delay 1000");
  EXPECT_EQ(o.status, 0) << o.out;
}

TEST(MarginsCommand, BadCoefficientsAreUsageErrors) {
  Output o = runMtp("margins --num 1,x --den 1,1");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("'x' is not a number"), std::string::npos) << o.out;
  o = runMtp("margins --num 1 --den 0,0");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.out.find("denominator"), std::string::npos) << o.out;
  o = runMtp("margins --num 1 --den 1,1 --delay -1");
  EXPECT_EQ(o.status, 2);
}
