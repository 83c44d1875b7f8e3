#include "mtp/geometry/Pose2.h"

#include <gtest/gtest.h>

using namespace mtp;

TEST(Pose2, WrapPiMapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapPi(std::numbers::pi), std::numbers::pi);
  EXPECT_DOUBLE_EQ(wrapPi(-std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(wrapPi(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(wrapPeriod(0.8, std::numbers::pi / 2), 0.8 - std::numbers::pi / 2, 1e-15);
}

TEST(Pose2, InverseComposesToIdentity) {
  const Pose2 p{10.0, -3.0, 0.7};
  const Pose2 id = p * p.inverse();
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
  const Eigen::Vector2d q = p.inverse().apply(p.apply({1.0, 2.0}));
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), 2.0, 1e-12);
}
