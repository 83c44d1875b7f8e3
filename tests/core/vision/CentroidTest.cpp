#include "mtp/vision/Centroid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace mtp {
namespace {

TEST(Centroid, SymmetricProfileGivesItsCentre) {
  const std::vector<std::uint8_t> p{5, 5, 40, 200, 255, 200, 40, 5, 5};
  EXPECT_NEAR(intensityCentroid(p.data(), 1, 0, 9, 5.0), 4.0, 1e-12);
  EXPECT_NEAR(thresholdedCentroid(p.data(), 1, 0, 9, 10.0), 4.0, 1e-12);
}

TEST(Centroid, AsymmetricProfileMatchesEquation4_10) {
  const std::vector<std::uint8_t> p{0, 10, 100, 50, 0};
  // Σ x·I / Σ I = (1·10 + 2·100 + 3·50) / 160
  EXPECT_NEAR(intensityCentroid(p.data(), 1, 0, 5, 0.0), 360.0 / 160.0, 1e-12);
  // Remark 4.1: only samples above the threshold (here 20) count.
  EXPECT_NEAR(thresholdedCentroid(p.data(), 1, 0, 5, 20.0), (200.0 + 150.0) / 150.0, 1e-12);
}

TEST(Centroid, StridedColumnAndEmptyWeights) {
  // A 3-wide image column: stride 3, values at indices 0, 3, 6, 9.
  const std::vector<std::uint8_t> img{9, 0, 0, 50, 0, 0, 50, 0, 0, 9, 0, 0};
  EXPECT_NEAR(intensityCentroid(img.data(), 3, 0, 4, 9.0), 1.5, 1e-12);
  const std::vector<std::uint8_t> flat{7, 7, 7};
  EXPECT_TRUE(std::isnan(intensityCentroid(flat.data(), 1, 0, 3, 7.0)));
  EXPECT_TRUE(std::isnan(thresholdedCentroid(flat.data(), 1, 0, 3, 10.0)));
}

TEST(Centroid, BackgroundSubtractionRemovesPedestalBias) {
  // A peak at 6 on a pedestal of 20 over a window [0, 10) centred at 4.5: without subtracting the
  // pedestal the centroid is pulled towards the window centre.
  std::vector<std::uint8_t> p(10, 20);
  p[5] = 120;
  p[6] = 220;
  p[7] = 120;
  EXPECT_NEAR(intensityCentroid(p.data(), 1, 0, 10, 20.0), 6.0, 1e-12);
  EXPECT_LT(intensityCentroid(p.data(), 1, 0, 10, 0.0), 5.9);
}

}  // namespace
}  // namespace mtp
