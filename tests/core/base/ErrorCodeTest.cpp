#include "mtp/base/ErrorCode.h"

#include <gtest/gtest.h>

#include <sstream>

#include "mtp/base/Result.h"
#include "mtp/io/IoErrc.h"
#include "mtp/vision/VisionErrc.h"

namespace mtp {
namespace {

TEST(ErrorCode, CarriesTheSnakeCaseNameAndTheArea) {
  const std::error_code ec = VisionErrc::TooSmall;
  EXPECT_EQ(ec.message(), "too_small");
  EXPECT_STREQ(ec.category().name(), "vision");
  EXPECT_TRUE(ec);  // a set error, never the 0 of success
  EXPECT_EQ(ec, VisionErrc::TooSmall);
  EXPECT_NE(ec, VisionErrc::TooLarge);
}

TEST(ErrorCode, SameNameInTwoAreasIsTwoCodes) {
  // "bad_profile" is a JSON profile in io and an intensity profile in vision.
  const std::error_code io = IoErrc::BadProfile;
  const std::error_code vision = VisionErrc::BadProfile;
  EXPECT_EQ(io.message(), vision.message());
  EXPECT_NE(io, vision);
}

TEST(ErrorCode, AValueOutsideTheTableIsNamedUnknown) {
  const std::error_code ec(999, errcCategory<VisionErrc>());
  EXPECT_EQ(ec.message(), "unknown_999");
  EXPECT_EQ(errcName(static_cast<VisionErrc>(999)), "");
}

TEST(ErrorCode, ErrorGivesNameAndTextAndCompares) {
  const Error e{IoErrc::OutputExists, "out.json exists"};
  EXPECT_EQ(e.name(), "output_exists");
  EXPECT_EQ(e.text(), "output_exists: out.json exists");
  EXPECT_EQ(e, (Error{IoErrc::OutputExists, "out.json exists"}));
  EXPECT_NE(e, (Error{IoErrc::OutputWrite, "out.json exists"}));
  const Status s = Status::fail(IoErrc::OutputWrite, "disk full");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, IoErrc::OutputWrite);
}

TEST(ErrorCode, PrintsItsName) {
  std::ostringstream os;
  os << VisionErrc::NoTarget;
  EXPECT_EQ(os.str(), "no_target");
}

}  // namespace
}  // namespace mtp
