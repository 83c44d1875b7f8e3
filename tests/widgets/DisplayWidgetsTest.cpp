// Camera view statistics, image view mapping, target window pixel-exactness and the screen chooser.
#include <gtest/gtest.h>

#include <QGuiApplication>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QSignalSpy>
#include <QTest>
#include <QWindow>
#include <cmath>
#include <random>

#include "mtp/widgets/CameraPanel.h"
#include "mtp/widgets/FrameHistogram.h"
#include "mtp/widgets/ImageView.h"
#include "mtp/widgets/ScreenChooser.h"
#include "mtp/widgets/TargetWindow.h"

namespace {

QImage twoLevelImage(int w, int h, int low, int high, int highPixels) {
  QImage img(w, h, QImage::Format_Grayscale8);
  img.fill(low);
  for (int i = 0; i < highPixels; ++i) img.scanLine(i / w)[i % w] = uchar(high);
  return img;
}

}  // namespace

TEST(FrameHistogram, ContrastFollowsEquation48) {
  // Half the pixels at 20, half at 230: eq. 4.8 gives (230 − 20)/(230 + 20) = 84 %.
  const auto s = mtp::FrameHistogram::of(twoLevelImage(100, 100, 20, 230, 5000));
  EXPECT_EQ(s.minLevel, 20);
  EXPECT_EQ(s.maxLevel, 230);
  EXPECT_NEAR(s.contrastPercent, 84.0, 1e-9);
  EXPECT_EQ(s.histogram[20] + s.histogram[230], 10000);
  EXPECT_FALSE(s.saturated());
}

TEST(FrameHistogram, FlagsSaturationAndIgnoresSingleHotPixel) {
  const auto hot = mtp::FrameHistogram::of(twoLevelImage(100, 100, 10, 255, 1));
  EXPECT_EQ(hot.maxLevel, 10);  // one pixel in 10 000 is below the 0.1 % quantile
  EXPECT_FALSE(hot.saturated());
  const auto sat = mtp::FrameHistogram::of(twoLevelImage(100, 100, 10, 255, 500));
  EXPECT_TRUE(sat.saturated());
  EXPECT_NEAR(sat.saturatedFraction, 0.05, 1e-12);
  EXPECT_EQ(mtp::FrameHistogram::of(QImage()).pixelCount, 0);
}

TEST(ImageView, MapsWidgetToImageAndBackAfterZoom) {
  mtp::ImageView view;
  view.resize(400, 300);
  view.setImage(twoLevelImage(640, 480, 0, 255, 0));
  view.setZoom(4.0, QPointF(100, 80));
  const QPointF ip = view.toImage(QPointF(123, 77));
  const QPointF back = view.toWidget(ip);
  EXPECT_NEAR(back.x(), 123, 1e-9);
  EXPECT_NEAR(back.y(), 77, 1e-9);
  // One image pixel spans four widget pixels.
  EXPECT_NEAR((view.toWidget(ip + QPointF(1, 0)) - back).x(), 4.0, 1e-9);
}

TEST(CameraPanel, ShowsFrameAndComputesContrast) {
  mtp::CameraPanel panel;
  mtp::CameraOverlay overlay;
  overlay.valid = true;
  overlay.hasIntersection = true;
  overlay.intersection = QPointF(319.5, 239.5);
  panel.showFrame(twoLevelImage(640, 480, 20, 230, 640 * 240), overlay);
  EXPECT_EQ(panel.framesShown(), 1);
  EXPECT_NEAR(panel.statistics().contrastPercent, 84.0, 1e-9);
  EXPECT_TRUE(panel.view()->overlay().hasIntersection);
}

TEST(TargetWindow, PaintsOneLcdPixelPerDevicePixelAtAnyRatio) {
  std::mt19937 rng(7);
  QImage lcd(64, 48, QImage::Format_RGB32);
  for (int y = 0; y < lcd.height(); ++y)
    for (int x = 0; x < lcd.width(); ++x)
      lcd.setPixel(x, y, qRgb(int(rng() % 256), int(rng() % 256), int(rng() % 256)));
  mtp::TargetWindow window;
  window.setTargetImage(lcd);
  for (const qreal dpr : {1.0, 2.0, 1.5}) {
    window.resize(int(std::ceil(80 / dpr)), int(std::ceil(60 / dpr)));
    QImage canvas(80, 60, QImage::Format_RGB32);
    canvas.setDevicePixelRatio(dpr);
    canvas.fill(Qt::red);
    window.render(&canvas);
    EXPECT_DOUBLE_EQ(window.lastDevicePixelRatio(), dpr);
    int mismatches = 0;
    for (int y = 0; y < lcd.height(); ++y)
      for (int x = 0; x < lcd.width(); ++x) mismatches += canvas.pixel(x, y) != lcd.pixel(x, y);
    EXPECT_EQ(mismatches, 0) << "dpr " << dpr;
    EXPECT_EQ(canvas.pixel(70, 50), qRgb(0, 0, 0)) << "outside the LCD image is black";
  }
  window.setBlank(true);
  QImage canvas(80, 60, QImage::Format_RGB32);
  window.render(&canvas);
  EXPECT_EQ(canvas.pixel(3, 3), qRgb(0, 0, 0));
}

TEST(TargetWindow, ChoosesTheScreenFromTheChooser) {
  mtp::ScreenChooser chooser;
  ASSERT_GE(chooser.screenCount(), 1);
  EXPECT_TRUE(mtp::ScreenChooser::describe(QGuiApplication::primaryScreen()).contains("Hz"));
  mtp::TargetWindow window;
  QObject::connect(&chooser, &mtp::ScreenChooser::showTargetRequested, &window, &mtp::TargetWindow::showOn);
  QSignalSpy painted(&window, &mtp::TargetWindow::imagePainted);
  window.setTargetImage(QImage(32, 32, QImage::Format_RGB32));
  auto* show = chooser.findChild<QPushButton*>("showTargetButton");
  ASSERT_NE(show, nullptr);
  QTest::mouseClick(show, Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_EQ(window.targetScreen(), chooser.selectedScreen());
  EXPECT_EQ(window.windowHandle()->screen(), chooser.selectedScreen());
  EXPECT_EQ(window.geometry(), chooser.selectedScreen()->geometry());
  EXPECT_TRUE(painted.count() > 0 || painted.wait(2000));
}

TEST(FrameHistogram, OneSaturationThresholdWithTheCameraCheck) {
  // 0.5 % of the pixels at 255 (a normal synthetic frame): the camera & target check calls that
  // exposure "ok", and so does the live view (it was red "SATURATED 0.5 %" at a 0.1 % limit).
  const auto normal = mtp::FrameHistogram::of(twoLevelImage(100, 100, 20, 255, 50));
  EXPECT_NEAR(normal.saturatedFraction, 0.005, 1e-12);
  EXPECT_FALSE(normal.saturated());
  EXPECT_EQ(normal.exposure(), mtp::exposureVerdict(0.005, normal.maxLevel));
  // Levels from kSaturatedLevelDn on count, as in the check: 2 % at 252 is saturated for both.
  const auto bright = mtp::FrameHistogram::of(twoLevelImage(100, 100, 20, 252, 200));
  EXPECT_NEAR(bright.saturatedFraction, 0.02, 1e-12);
  EXPECT_TRUE(bright.saturated());
  EXPECT_EQ(bright.exposure(), "saturated: reduce exposure or LCD brightness");
  EXPECT_EQ(bright.exposure(), mtp::exposureVerdict(0.02, 252));
}

TEST(CameraPanel, SaysWhatTheCameraCheckSaysAboutExposure) {
  mtp::CameraPanel panel;
  auto* warning = panel.findChild<QLabel*>("saturationWarning");
  ASSERT_NE(warning, nullptr);
  panel.showFrame(twoLevelImage(640, 480, 20, 255, 640 * 480 / 200), mtp::CameraOverlay{});  // 0.5 %
  EXPECT_TRUE(warning->text().startsWith("exposure ok")) << warning->text().toStdString();
  EXPECT_FALSE(warning->text().contains("SATURATED"));
  EXPECT_FALSE(warning->styleSheet().contains("#ff5050"));
}

TEST(TargetWindow, OnTheOnlyScreenKeepsTheCursorAndEscClosesIt) {
  ASSERT_EQ(QGuiApplication::screens().size(), 1);  // the offscreen platform: one screen
  mtp::TargetWindow window;
  window.showOn(QGuiApplication::primaryScreen());
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  EXPECT_FALSE(window.cursorHidden()) << "on the only screen the operator needs the cursor";
  QTest::keyClick(&window, Qt::Key_Escape);
  EXPECT_FALSE(window.isVisible()) << "Esc closes the target window";
  window.showOn(QGuiApplication::primaryScreen());
  EXPECT_TRUE(window.isVisible());
  window.hide();
}
