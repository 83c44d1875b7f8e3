#include "mtp/command/PathPlan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLimits.h"
#include "mtp/command/PathLoader.h"

namespace mtp {
namespace {

TEST(PathGenerators, HysteresisHas471PointsSpanning3By1p5MmAndCloses) {
  const PathPlan p = hysteresisPath();
  ASSERT_EQ(p.points.size(), 471u);
  double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
  for (const auto& q : p.points) {
    minX = std::min(minX, q.xUm);
    maxX = std::max(maxX, q.xUm);
    minY = std::min(minY, q.yUm);
    maxY = std::max(maxY, q.yUm);
  }
  EXPECT_NEAR(maxX - minX, 3000, 1);
  EXPECT_NEAR(maxY - minY, 1500, 60);
  EXPECT_EQ(p.points.front().xUm, 0);
  EXPECT_EQ(p.points.back().xUm, 0);
  EXPECT_EQ(p.points.back().yUm, 0);
  // Hysteresis: at mid-X the outgoing and returning branches differ in Y.
  EXPECT_GT(std::abs(p.points[118].yUm - p.points[352].yUm), 300);
  EXPECT_TRUE(checkPathLimits(p, PathLimits{}).ok());
}

TEST(PathGenerators, ShippedHysteresisCsvMatchesGenerator) {
  const auto loaded = loadPathFile(std::string(MTP_SOURCE_DIR) + "/resources/paths/hysteresis.csv");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const PathPlan gen = hysteresisPath();
  ASSERT_EQ(loaded->points.size(), gen.points.size());
  for (std::size_t i = 0; i < gen.points.size(); ++i) {
    EXPECT_NEAR(loaded->points[i].xUm, gen.points[i].xUm, 1e-3);
    EXPECT_NEAR(loaded->points[i].yUm, gen.points[i].yUm, 1e-3);
  }
}

TEST(PathPlan, SamplesLinearlyAndMeasuresDistanceToPolyline) {
  const PathPlan p = linePath(1000, 0, 500);
  EXPECT_NEAR(p.durationS(), 2.0, 1e-9);
  EXPECT_NEAR(p.sample(1.0).xUm, 500, 1e-9);
  EXPECT_NEAR(p.sample(5.0).xUm, 1000, 1e-9);
  EXPECT_NEAR(p.distanceUm(500, 3), 3, 1e-9);
  EXPECT_NEAR(p.distanceUm(1004, 3), 5, 1e-9);
}

TEST(PathGenerators, CircleRasterAndPointToPointReachTheirPoints) {
  const PathPlan c = circlePath(500, 1000);
  EXPECT_NEAR(c.sample(c.durationS() / 2).xUm, 1000, 1);
  const PathPlan r = rasterPath(1000, 100, 3, 1000);
  EXPECT_NEAR(r.points.back().xUm, 1000, 1e-9);
  EXPECT_NEAR(r.points.back().yUm, 200, 1e-9);
  const PathPlan ptp = pointToPointPath({{100, 0, 0}, {100, 100, 0}}, 1000, 0.5);
  EXPECT_NEAR(ptp.durationS(), 0.1 + 0.5 + 0.1 + 0.5, 1e-9);
  EXPECT_NEAR(ptp.sample(0.3).xUm, 100, 1e-9);  // dwelling
}

TEST(PathLoader, ParsesCsvWithHeaderAndOptionalTheta) {
  const auto p = parsePathCsv("t_s,x_um,y_um,theta_rad\n0,0,0,0\n0.5,10,20,0.001\n# c\n1.0,20,40\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_EQ(p->points.size(), 3u);
  EXPECT_DOUBLE_EQ(p->points[1].thetaRad, 0.001);
}

TEST(PathLoader, CsvErrorsNameTheLine) {
  const auto bad = parsePathCsv("t_s,x_um,y_um\n0,0,0\n0.1,abc,0\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("line 3"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("x_um"), std::string::npos);
  const auto back = parsePathCsv("0,0,0\n0,1,1\n");
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.error().message.find("line 2"), std::string::npos);
}

TEST(PathLoader, GcodeLinesArcsDwellUnitsAndRelativeMoves) {
  const auto p = parseGcode(
      "G21 G90 (metric, absolute)\nG1 X1 Y0 F60 ; 1 mm/s\nG4 P0.5\nG3 X1 Y2 I0 J1\nG91\nG1 X-1\nG20\nG1 Y0.1\n");
  ASSERT_TRUE(p.ok()) << p.error().message;
  const PathPoint end = p->points.back();
  EXPECT_NEAR(end.xUm, 0, 1e-6);
  EXPECT_NEAR(end.yUm, 2000 + 2540, 1e-6);
  // G1 X1 at 1 mm/s takes 1 s; then 0.5 s dwell.
  EXPECT_NEAR(p->sample(1.0).xUm, 1000, 1e-6);
  EXPECT_NEAR(p->sample(1.4).xUm, 1000, 1e-6);
  // Half circle of radius 1 mm (CCW about (1, 1)): passes x = 2 mm at y = 1 mm.
  double maxX = 0;
  for (const auto& q : p->points) maxX = std::max(maxX, q.xUm);
  EXPECT_NEAR(maxX, 2000, 1);
}

TEST(PathLoader, GcodeErrorsNameTheLine) {
  auto e = parseGcode("G1 X1 F100\nG5 X2\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2"), std::string::npos) << e.error().message;
  e = parseGcode("G90\nG1 X1\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: feed motion without F"), std::string::npos) << e.error().message;
  e = parseGcode("G1 F100 X1\nG2 X5 Y5 I1 J0\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: arc"), std::string::npos) << e.error().message;
  e = parseGcode("G1 X1 F100 Q3\n");
  ASSERT_FALSE(e.ok());
}

TEST(PathLimits, RejectsTravelSpeedAndAcceleration) {
  PathLimits lim;
  lim.travelXUm = 500;
  auto s = checkPathLimits(linePath(1000, 0, 100), lim);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("X travel"), std::string::npos);
  lim = PathLimits{};
  lim.maxSpeedUmS = 50;
  s = checkPathLimits(linePath(0, 1000, 100), lim);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("Y speed"), std::string::npos);
  lim = PathLimits{};
  lim.maxAccelUmS2 = 1000;
  s = checkPathLimits(rasterPath(1000, 100, 2, 1000), lim);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("acceleration"), std::string::npos);
}

// A few bytes of path file must not make the loader sample for hours or allocate gigabytes: each
// line is checked against the limits from its own numbers before its samples exist.
TEST(PathLoader, GcodeLimitsAreCheckedBeforeSampling) {
  auto e = parseGcode("G1 X1 F0.00006\n");  // 1 mm at 0.001 µm/s: 1e6 s, 1e8 samples
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 1: the path would last"), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find("28800 s"), std::string::npos) << e.error().message;
  e = parseGcode("G21\nG0 X1000000\n");  // 1e9 µm
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: X 1e+09 µm is beyond the travel limit 25000 µm"), std::string::npos)
      << e.error().message;
  e = parseGcode("G1 X1 Y-30 F100\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 1: Y -30000 µm"), std::string::npos) << e.error().message;
  e = parseGcode("G1 X1 F100\nG4 P1000000000\n");  // a 1e9 s hold
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: the path would last"), std::string::npos) << e.error().message;
  e = parseGcode("G1 X1 F100\nG2 X1 Y0 I20 J0\n");  // a full circle reaching x = 41 mm
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: X"), std::string::npos) << e.error().message;
  PathLimits few;
  few.maxPoints = 1000;
  e = parseGcode("G1 X1 F1\nG1 X2\n", "g", 2000, 0.01, few);  // 60 s each at 10 ms: 6000 samples
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 1: the path would have 6001 points, over the limit 1000"), std::string::npos)
      << e.error().message;
  PathLimits wide;
  wide.travelXUm = 1e6;
  EXPECT_TRUE(parseGcode("G0 X100\n", "g", 2000, 0.01, wide).ok()) << "the limits given are the ones applied";
}

TEST(PathLoader, CsvLimitsNameTheLine) {
  auto e = parsePathCsv("t_s,x_um,y_um\n0,0,0\n1e9,0,0\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 3: the path would last 1e+09 s"), std::string::npos) << e.error().message;
  e = parsePathCsv("0,5,5\n1,5,1e9\n");
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 2: Y"), std::string::npos) << e.error().message;
  PathLimits few;
  few.maxPoints = 2;
  e = parsePathCsv("0,0,0\n1,0,0\n2,0,0\n", "c", few);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("line 3: the path would have 3 points"), std::string::npos) << e.error().message;
}

TEST(PathLimits, RejectsTooLongAndTooManyPointsFirst) {
  PathLimits lim;
  lim.maxDurationS = 1;
  auto s = checkPathLimits(linePath(1000, 0, 100), lim);  // 10 s
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("lasts 10 s, over the limit 1 s"), std::string::npos) << s.error().message;
  lim = PathLimits{};
  lim.maxPoints = 10;
  s = checkPathLimits(linePath(1000, 0, 100), lim);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("1001 points, over the limit 10"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace mtp
