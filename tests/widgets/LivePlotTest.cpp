// Plot export: PNG and SVG at a chosen size with a title; the title is for the file only.
#include <gtest/gtest.h>

#include <qcustomplot.h>

#include <QFile>
#include <QImage>
#include <QTemporaryDir>

#include "mtp/widgets/TimePlot.h"

namespace {

/// A plot with one series, 1 s of samples.
void fill(mtp::TimePlot& plot) {
  const int a = plot.addSeries("a", Qt::blue);
  for (int i = 0; i <= 100; ++i) plot.append(a, i * 0.01, i);
  plot.refresh();
}

/// Dark pixels in the top `rows` rows of `img`.
int darkPixelsOnTop(const QImage& img, int rows) {
  int n = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < img.width(); ++x) n += qGray(img.pixel(x, y)) < 100 ? 1 : 0;
  return n;
}

}  // namespace

TEST(LivePlot, ExportsPngAtTheChosenSizeWithATitleAbove) {
  mtp::TimePlot plot("v", "µm/s");
  plot.resize(400, 300);
  fill(plot);
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  QString error;
  ASSERT_TRUE(plot.exportTo(dir.filePath("plain.png"), &error, {QSize(800, 500), {}})) << error.toStdString();
  ASSERT_TRUE(plot.exportTo(dir.filePath("titled.png"), &error, {QSize(800, 500), "Velocity of run 12"}))
      << error.toStdString();
  const QImage plain(dir.filePath("plain.png")), titled(dir.filePath("titled.png"));
  EXPECT_EQ(plain.size(), QSize(800, 500));
  EXPECT_EQ(titled.size(), QSize(800, 500));
  // The title's glyphs sit in the top band, where the untitled export has only the frame.
  EXPECT_GT(darkPixelsOnTop(titled, 22), darkPixelsOnTop(plain, 22) + 30);
  EXPECT_EQ(plot.plot()->plotLayout()->rowCount(), 1) << "the widget's layout is restored";
}

TEST(LivePlot, ExportsSvgAtTheChosenSizeWithItsTitle) {
  mtp::TimePlot plot("v", "µm/s");
  plot.resize(400, 300);
  fill(plot);
  QTemporaryDir dir;
  const QString file = dir.filePath("v.svg");
  QString error;
  ASSERT_TRUE(plot.exportTo(file, &error, {QSize(640, 360), "Predictor error"})) << error.toStdString();
  QFile f(file);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString svg = QString::fromUtf8(f.readAll());
  EXPECT_TRUE(svg.contains("<svg"));
  EXPECT_TRUE(svg.contains("viewBox=\"0 0 640 360\"")) << svg.left(600).toStdString();
  EXPECT_TRUE(svg.contains("<title>Predictor error</title>"));
  EXPECT_TRUE(svg.contains("<polyline") || svg.contains("<path")) << "the data are drawn as vectors";
}

TEST(LivePlot, RefusesAnUnusableSizeOrFormat) {
  mtp::TimePlot plot("v", "µm/s");
  fill(plot);
  QTemporaryDir dir;
  QString error;
  EXPECT_FALSE(plot.exportTo(dir.filePath("v.png"), &error, {QSize(20000, 100), {}}));
  EXPECT_TRUE(error.contains("16…10000")) << error.toStdString();
  EXPECT_FALSE(plot.exportTo(dir.filePath("v.gif"), &error));
  EXPECT_TRUE(error.contains(".svg"));
}
