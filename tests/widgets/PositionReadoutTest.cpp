// The digital position readout (issue 19, Operating): X, Y (µm) and θ (mrad) from vision and the
// encoders, the following error and σ, in stage coordinates; the camera overlay names its frames.
#include "mtp/widgets/PositionReadout.h"

#include <gtest/gtest.h>

#include <QComboBox>
#include <QDockWidget>
#include <QTest>
#include <cmath>

#include "mtp/runtime/LiveFrame.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/ImageView.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunPanel.h"

using mtp::Pose2;
using mtp::PositionReadout;
using Col = mtp::PositionReadout::Column;

TEST(PositionReadout, ShowsStageUnitsAndTheRunningSigmaWhileStill) {
  PositionReadout dro;
  EXPECT_EQ(dro.cellText(0, Col::Vision), QStringLiteral("—"));
  EXPECT_FALSE(dro.sigma().has_value());

  // θ is shown in mrad: 1.234 mrad from 0.001234 rad.
  dro.showEncoder(Pose2{1234.5678, -20.004, 0.001234});
  EXPECT_EQ(dro.cellText(0, Col::Encoder), QStringLiteral("1234.57"));
  EXPECT_EQ(dro.cellText(1, Col::Encoder), QStringLiteral("-20.00"));
  EXPECT_EQ(dro.cellText(2, Col::Encoder), QStringLiteral("1.234"));
  dro.showFollowingError(Pose2{0.5, -0.25, 2e-6});
  EXPECT_EQ(dro.cellText(0, Col::FollowingError), QStringLiteral("0.50"));
  EXPECT_EQ(dro.cellText(2, Col::FollowingError), QStringLiteral("0.002"));

  // Still: x alternates ±0.3 µm around 100 → sample σ = 0.3·sqrt(n/(n−1)) for even n.
  const Pose2 still{100, 50, 0};
  for (int i = 0; i < PositionReadout::kSigmaMinSamples - 1; ++i)
    dro.addVision(Pose2{100 + (i % 2 ? 0.3 : -0.3), 50, 0}, still);
  EXPECT_FALSE(dro.sigma().has_value()) << "σ needs kSigmaMinSamples";
  EXPECT_EQ(dro.cellText(0, Col::Sigma), QStringLiteral("—"));
  for (int i = PositionReadout::kSigmaMinSamples - 1; i < 10; ++i)
    dro.addVision(Pose2{100 + (i % 2 ? 0.3 : -0.3), 50, 0}, still);
  ASSERT_TRUE(dro.sigma().has_value());
  EXPECT_NEAR(dro.sigma()->x, 0.3 * std::sqrt(10.0 / 9.0), 1e-9);
  EXPECT_NEAR(dro.sigma()->y, 0.0, 1e-9);
  EXPECT_EQ(dro.cellText(0, Col::Sigma), QStringLiteral("%1").arg(0.3 * std::sqrt(10.0 / 9.0), 0, 'f', 3));
  EXPECT_EQ(dro.cellText(0, Col::Vision), QStringLiteral("100.30"));

  // The window keeps the last kSigmaWindow measurements.
  for (int i = 0; i < 2 * PositionReadout::kSigmaWindow; ++i) dro.addVision(still, still);
  EXPECT_EQ(dro.stillSamples(), PositionReadout::kSigmaWindow);
  EXPECT_NEAR(dro.sigma()->x, 0.0, 1e-12);

  // The stage moves (encoder beyond kStillUm): the window restarts, σ is unknown again.
  dro.addVision(Pose2{110, 50, 0}, Pose2{110, 50, 0});
  EXPECT_EQ(dro.stillSamples(), 1);
  EXPECT_FALSE(dro.sigma().has_value());

  // A σ reported by the estimator replaces the running one until withdrawn.
  dro.setReportedSigma(Pose2{0.12, 0.34, 5e-6});
  ASSERT_TRUE(dro.sigma().has_value());
  EXPECT_EQ(dro.cellText(1, Col::Sigma), QStringLiteral("0.340"));
  EXPECT_EQ(dro.cellText(2, Col::Sigma), QStringLiteral("0.0050"));
  dro.setReportedSigma(std::nullopt);
  EXPECT_FALSE(dro.sigma().has_value());

  dro.clear();
  EXPECT_EQ(dro.cellText(0, Col::Encoder), QStringLiteral("—"));
  EXPECT_EQ(dro.stillSamples(), 0);
}

TEST(ImageView, OverlayTextNamesTheFrameOfEveryCoordinate) {
  mtp::CameraOverlay o;
  o.valid = true;
  o.hasIntersection = true;
  o.intersection = QPointF(812.4, 603.1);
  o.xUm = 12.345;
  o.yUm = -3.2;
  o.thetaRad = 1.5e-4;
  const QStringList lines = mtp::ImageView::overlayText(o);
  ASSERT_EQ(lines.size(), 2);
  EXPECT_TRUE(lines[0].startsWith("camera frame")) << lines[0].toStdString();
  EXPECT_TRUE(lines[0].contains("812.40 px")) << lines[0].toStdString();
  EXPECT_TRUE(lines[1].startsWith("stage frame")) << lines[1].toStdString();
  EXPECT_TRUE(lines[1].contains("12.35 µm")) << lines[1].toStdString();
  EXPECT_TRUE(lines[1].contains("0.150 mrad")) << lines[1].toStdString();
  o.valid = false;
  o.note = "no estimate";
  EXPECT_EQ(mtp::ImageView::overlayText(o), QStringList{"no estimate"});
}

TEST(PositionReadout, MainWindowShowsARunsPositionInTheDock) {
  mtp::EStopState::application()->reset();
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  auto* dock = w.findChild<QDockWidget*>("positionDock");
  ASSERT_NE(dock, nullptr);
  EXPECT_TRUE(dock->isVisible());
  PositionReadout* dro = w.positionReadout();
  ASSERT_EQ(dock->widget(), dro);

  auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
  ASSERT_NE(vision, nullptr);
  vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Model)));
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  std::vector<mtp::TickSample> ticks;
  QObject::connect(w.controller(), &mtp::RunController::ticksDrained,
                   [&](const std::vector<mtp::TickSample>& t) { ticks.insert(ticks.end(), t.begin(), t.end()); });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return ticks.size() > 400 && dro->cellText(0, Col::Vision) != "—"; }, 20000));
  w.controller()->pause();
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.controller()->progress().state == mtp::RunState::Paused; }, 5000));
  // Still: once the stage has settled, vision measurements of it at rest fill the σ window.
  ASSERT_TRUE(QTest::qWaitFor([&] { return dro->sigma().has_value(); }, 5000))
      << "still samples: " << dro->stillSamples();

  // Encoder column = the encoders of the newest tick; vision agrees with them within the model's
  // noise (σ 0.35 µm) and the stage's motion between a frame and the tick.
  const mtp::TickSample& last = ticks.back();
  EXPECT_NEAR(dro->cellText(0, Col::Encoder).toDouble(), last.encoder[0], 0.011);
  EXPECT_NEAR(dro->cellText(1, Col::Encoder).toDouble(), last.encoder[1], 0.011);
  EXPECT_NEAR(dro->cellText(0, Col::Vision).toDouble(), last.truth.x, 5.0);
  EXPECT_NEAR(dro->cellText(1, Col::Vision).toDouble(), last.truth.y, 5.0);
  EXPECT_GT(std::abs(last.encoder[0]), 1.0) << "the line path moved the stage";
  EXPECT_LT(std::abs(dro->cellText(0, Col::FollowingError).toDouble()), 50.0);
  EXPECT_GT(dro->sigma()->x, 0.05);
  EXPECT_LT(dro->sigma()->x, 1.5);
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 5000));
}

TEST(PositionReadout, RenderVisionShowsTheEstimatorsOwnSigma) {
  // With the real estimator in the loop, σ is the estimate's own (per-frame covariance through the
  // optics), the one of the frame the camera dock shows; model vision has no estimate (running σ).
  mtp::EStopState::application()->reset();
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  PositionReadout* dro = w.positionReadout();
  auto* vision = w.runPanel()->findChild<QComboBox*>("visionCombo");
  ASSERT_NE(vision, nullptr);
  vision->setCurrentIndex(vision->findData(int(mtp::VisionMode::Render)));
  ASSERT_TRUE(w.runPanel()->selectPath("line"));
  std::shared_ptr<const mtp::LiveFrame> estimated;
  QObject::connect(w.controller(), &mtp::RunController::liveFrame, [&](const std::shared_ptr<const mtp::LiveFrame>& f) {
    if (f && f->estimated) estimated = f;
  });
  QString error;
  ASSERT_TRUE(w.startRun(&error)) << error.toStdString();
  ASSERT_TRUE(QTest::qWaitFor([&] { return estimated != nullptr; }, 20000)) << "no estimated live frame";
  const std::shared_ptr<const mtp::LiveFrame> frame = estimated;
  ASSERT_TRUE(dro->sigma().has_value());
  EXPECT_GT(frame->estimate.sigmaXUm, 0.0);
  EXPECT_LT(frame->estimate.sigmaXUm, 0.5) << "µm: a rendered frame's σ is far below the model's noise";
  // The window's own slot ran first for this frame (connected in its constructor).
  EXPECT_DOUBLE_EQ(dro->sigma()->x, frame->estimate.sigmaXUm);
  EXPECT_DOUBLE_EQ(dro->sigma()->y, frame->estimate.sigmaYUm);
  w.controller()->stop();
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.controller()->active(); }, 5000));
}
