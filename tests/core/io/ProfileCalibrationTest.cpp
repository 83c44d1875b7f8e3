#include "mtp/io/ProfileCalibration.h"

#include <gtest/gtest.h>

#include "mtp/io/ConfigError.h"
#include "mtp/io/IoErrc.h"
#include "mtp/io/ProfileSchema.h"
#include "mtp/io/Setup.h"

using namespace mtp;
using nlohmann::json;

namespace {
json profile() {
  json doc = toJson(defaultSetup());
  migrateProfile(doc);
  return doc;
}
CalibrationRecord magnification(double invM, double pitchV) {
  CalibrationRecord r;
  r.kind = "magnification";
  r.values = {{"optics.inv_magnification", invM}, {"lcd.pitch_v_um", pitchV}};
  r.figures = {{"frames", 50}, {"sigma_rel", 1e-4}};
  r.source = "test";
  return r;
}
}  // namespace

TEST(ProfileCalibration, ApplyWritesValuesAndRecordsWhatTheyReplaced) {
  json doc = profile();
  auto rec = applyCalibration(doc, magnification(7.9, 293.8));
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  EXPECT_DOUBLE_EQ(doc["optics"]["inv_magnification"].get<double>(), 7.9);
  EXPECT_DOUBLE_EQ(doc["lcd"]["pitch_v_um"].get<double>(), 293.8);
  EXPECT_DOUBLE_EQ(rec->previous["optics.inv_magnification"].get<double>(), 7.6641);
  EXPECT_FALSE(rec->id.empty());
  EXPECT_FALSE(rec->dateUtc.empty());
  EXPECT_EQ(activeCalibrationIds(doc), std::vector<std::string>{rec->id});
  EXPECT_EQ(calibrationHistory(doc).size(), 1u);
  EXPECT_EQ(parseSetup(doc).camera.invMagnification, 7.9);
  EXPECT_EQ(calibrationStatusText(doc), rec->id);
}

TEST(ProfileCalibration, RestoreBringsBackThePreviousCalibrationThenTheUncalibratedValues) {
  json doc = profile();
  auto a = applyCalibration(doc, magnification(7.7, 294.1));
  auto b = applyCalibration(doc, magnification(7.9, 293.8));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(b->replaces, a->id);
  EXPECT_EQ(calibrationHistory(doc)[0].status, "superseded");

  auto undone = restorePreviousCalibration(doc, "magnification");
  ASSERT_TRUE(undone.ok());
  EXPECT_EQ(undone->id, b->id);
  EXPECT_DOUBLE_EQ(doc["optics"]["inv_magnification"].get<double>(), 7.7);
  EXPECT_EQ(activeCalibration(doc, "magnification")->id, a->id);
  EXPECT_EQ(calibrationHistory(doc)[1].status, "withdrawn");
  EXPECT_EQ(calibrationHistory(doc)[0].status, "active");

  ASSERT_TRUE(restorePreviousCalibration(doc, "magnification").ok());
  EXPECT_DOUBLE_EQ(doc["optics"]["inv_magnification"].get<double>(), 7.6641);
  EXPECT_TRUE(activeCalibrationIds(doc).empty());
  EXPECT_EQ(calibrationStatusText(doc), "uncalibrated");
  EXPECT_EQ(calibrationHistory(doc).size(), 2u) << "history is kept";
  auto none = restorePreviousCalibration(doc, "magnification");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, IoErrc::NoActiveCalibration);
}

TEST(ProfileCalibration, RestoringAKeyThatWasAbsentRemovesIt) {
  json doc = profile();
  CalibrationRecord r;
  r.kind = "friction";
  r.values = {{"stage.x.friction_threshold_pos_v", 1.25}};
  ASSERT_TRUE(applyCalibration(doc, r).ok());
  EXPECT_DOUBLE_EQ(profileValue(doc, "stage.x.friction_threshold_pos_v").get<double>(), 1.25);
  ASSERT_TRUE(restorePreviousCalibration(doc, "friction").ok());
  EXPECT_TRUE(profileValue(doc, "stage.x.friction_threshold_pos_v").is_null());
}

TEST(ProfileCalibration, RefusesBadRecordsWithoutTouchingTheProfile) {
  json doc = profile();
  const json before = doc;
  CalibrationRecord noValues;
  noValues.kind = "magnification";
  EXPECT_EQ(applyCalibration(doc, noValues).error().code, IoErrc::BadRecord);
  CalibrationRecord badKey = magnification(7.9, 294);
  badKey.values["optics..x"] = 1;
  EXPECT_EQ(applyCalibration(doc, badKey).error().code, IoErrc::BadRecord);
  CalibrationRecord throughNumber = magnification(7.9, 294);
  throughNumber.values["optics.inv_magnification.sub"] = 1;  // parent is a number
  EXPECT_EQ(applyCalibration(doc, throughNumber).error().code, IoErrc::BadRecord);
  EXPECT_EQ(doc, before);

  auto first = applyCalibration(doc, magnification(7.9, 294));
  ASSERT_TRUE(first.ok());
  CalibrationRecord dup = magnification(7.8, 294);
  dup.id = first->id;
  EXPECT_EQ(applyCalibration(doc, dup).error().code, IoErrc::DuplicateId);
}

TEST(ProfileCalibration, MalformedHistoryIsAConfigErrorNamingTheKey) {
  json doc = profile();
  doc["calibrations"]["history"] = json::array({json{{"kind", "magnification"}}});
  try {
    calibrationHistory(doc);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "calibrations.history[0].id");
  }
  doc["calibrations"]["history"] = json::array();
  doc["calibrations"]["active"] = {{"magnification", 3}};
  EXPECT_THROW(activeCalibrations(doc), ConfigError);
}

TEST(ProfileCalibration, RecordRoundTripsThroughJson) {
  CalibrationRecord r = magnification(7.9, 293.8);
  r.id = "magnification-x";
  r.dateUtc = "2026-12-13T01:02:03Z";
  r.replaces = "magnification-w";
  r.simulated = true;
  r.status = "superseded";
  EXPECT_EQ(calibrationRecordFromJson(toJson(r), "r"), r);
  EXPECT_EQ(newCalibrationId("friction", "2026-12-13T01:02:03Z", 0x3f2a), "friction-20261213T010203Z-3f2a");
}
