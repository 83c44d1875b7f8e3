// GUI runs start from the profile through applyProfile, the CLI's code path: a calibrated profile's
// motor model Ĝ, friction threshold, gains and safety limits reach the RunConfig of the run the
// main window starts, with the run panel's own fields over them; a bad run key refuses the profile.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QCoreApplication>
#include <QFile>
#include <QTest>
#include <filesystem>

#include "mtp/control/MotorModel.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/io/ProfileSchema.h"
#include "mtp/runtime/RunConfigProfile.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/ParametersPanel.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"

namespace {

QString tempProfile(const char* tag) {
  static int calls = 0;
  return QString::fromStdString(std::filesystem::temp_directory_path().string()) +
         QStringLiteral("/mtp-gui-profile-%1-%2-%3.json").arg(QCoreApplication::applicationPid()).arg(++calls).arg(tag);
}

void write(const QString& file, const nlohmann::json& doc) {
  QFile f(file);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write(QByteArray::fromStdString(doc.dump(2)));
}

/// The default profile with a sysid and a friction calibration accepted (as the wizards do), a
/// controller gain and two safety limits of the operator's.
nlohmann::json calibratedProfile() {
  nlohmann::json doc = mtp::toJson(mtp::defaultProfile().setup);
  mtp::migrateProfile(doc);
  const mtp::ArxParams a = mtp::arxFromMotor(mtp::MotorParams{88.0, 1.5 * 970.6}, 0.001);
  const nlohmann::json arx = {{"a1", a.a1}, {"a2", a.a2}, {"b0", a.b0}, {"dt_s", a.dtS}};
  mtp::CalibrationRecord sysid;
  sysid.kind = "sysid";
  sysid.values = {{"stage.x.arx", arx}, {"stage.y.arx", arx}};
  EXPECT_TRUE(mtp::applyCalibration(doc, sysid).ok());
  mtp::CalibrationRecord friction;
  friction.kind = "friction";
  friction.values = {{"controller.friction_threshold_v", 2.5}};
  EXPECT_TRUE(mtp::applyCalibration(doc, friction).ok());
  doc["controller"]["predictor_model"] = "friction_threshold";
  doc["controller"]["x"] = {{"kp", 0.06}};
  doc["safety"] = {{"vision_encoder_um", 150.0}, {"travel_x_um", 30000.0}};
  return doc;
}

}  // namespace

TEST(WorkbenchProfile, ACalibratedProfilesModelReachesTheGuiRun) {
  mtp::MainWindow w;
  const QString file = tempProfile("calibrated");
  write(file, calibratedProfile());
  QString error;
  ASSERT_TRUE(w.loadProfile(file, &error)) << error.toStdString();
  // What the CLI's `mtp simulate --profile` starts from.
  const mtp::RunConfig cli = mtp::applyProfile(mtp::loadProfile(file.toStdString()).setup);
  ASSERT_NE(cli.model, mtp::PredictorModel{});
  EXPECT_EQ(w.controller()->profileConfig(), cli);
  // The panels show the profile: gains in Parameters, its travel in the run panel's limits check.
  EXPECT_DOUBLE_EQ(w.parametersPanel()->params().x.kp, 0.06);
  EXPECT_DOUBLE_EQ(w.runPanel()->limits().travelXUm, 30000.0);

  auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
  ASSERT_NE(vision, nullptr);
  vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  const mtp::RunConfig& run = w.controller()->runConfig();
  EXPECT_EQ(run.model, cli.model);  // Ĝ (stage.x|y.arx) and V_th with the threshold variant
  EXPECT_DOUBLE_EQ(run.model.x.b0, cli.model.x.b0);
  EXPECT_EQ(run.model.variant, mtp::PredictorVariant::FrictionThreshold);
  EXPECT_DOUBLE_EQ(run.model.frictionThresholdV, 2.5);
  EXPECT_EQ(run.controller, cli.controller);
  EXPECT_DOUBLE_EQ(run.safety.visionEncoderUm, 150.0);
  EXPECT_EQ(run.safety.path, cli.safety.path);
  // The panel's fields are the run's own.
  EXPECT_EQ(run.vision, mtp::VisionMode::Model);
  EXPECT_EQ(run.pacing, mtp::Pacing::RealTime);
  EXPECT_EQ(run.path.name, w.runPanel()->path().name);
  w.controller()->stop();

  // Back to a profile without calibrations: the nominal model again (nothing sticks).
  const QString plain = tempProfile("plain");
  write(plain, mtp::toJson(mtp::defaultProfile().setup));
  ASSERT_TRUE(w.loadProfile(plain, &error)) << error.toStdString();
  EXPECT_EQ(w.controller()->profileConfig().model, mtp::PredictorModel{});
  EXPECT_DOUBLE_EQ(w.parametersPanel()->params().x.kp, mtp::AxisGains{}.kp);
  QFile::remove(file);
  QFile::remove(plain);
}

TEST(WorkbenchProfile, ABadRunKeyRefusesTheProfileAndNamesIt) {
  mtp::MainWindow w;
  nlohmann::json doc = calibratedProfile();
  doc["safety"]["vision_encoder_um"] = -1.0;
  const QString file = tempProfile("bad");
  write(file, doc);
  QString error;
  EXPECT_FALSE(w.loadProfile(file, &error));
  EXPECT_TRUE(error.contains("safety.vision_encoder_um")) << error.toStdString();
  EXPECT_EQ(w.controller()->profileConfig().model, mtp::PredictorModel{}) << "the previous profile stays";
  QFile::remove(file);
}
