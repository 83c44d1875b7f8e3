// Plot export: PNG and SVG at a chosen size with a title; the title is for the file only.
#include <gtest/gtest.h>

#include <qcustomplot.h>

#include <QAction>
#include <QApplication>
#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>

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
  const int rows = plot.plot()->plotLayout()->rowCount();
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
  EXPECT_EQ(plot.plot()->plotLayout()->rowCount(), rows) << "the widget's layout is restored";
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

TEST(LivePlot, TheLegendSitsUnderTheDataAndHidingItGivesTheDataItsRow) {
  // Legends sat inside the axis rect, on the data, in almost every plot.
  mtp::TimePlot plot("v", "v [µm/s]");
  plot.resize(400, 300);
  for (const char* name : {"v_x actual", "v_y actual", "v_x desired", "v_y desired"}) plot.addSeries(name, Qt::blue);
  fill(plot);
  plot.plot()->replot();
  const QRect data = plot.plot()->axisRect()->outerRect();
  const QRect legend = plot.plot()->legend->outerRect();
  EXPECT_TRUE(plot.plot()->legend->visible());
  EXPECT_FALSE(data.intersects(legend)) << "legend on the data";
  EXPECT_GE(legend.top(), data.bottom());
  for (int i = 0; i < plot.plot()->graphCount(); ++i)
    EXPECT_TRUE(plot.plot()->legend->hasItemWithPlottable(plot.plot()->graph(i))) << i;
  plot.findChild<QAction*>("legendAction")->trigger();
  plot.plot()->replot();
  EXPECT_FALSE(plot.plot()->legend->visible());
  EXPECT_GT(plot.plot()->axisRect()->outerRect().height(), data.height()) << "the data takes the legend's row";
  plot.findChild<QAction*>("legendAction")->trigger();
  plot.plot()->replot();
  EXPECT_EQ(plot.plot()->axisRect()->outerRect(), data);
}

TEST(LivePlot, LegendEntriesAndTickLabelsFitThePlotsWidth) {
  // At 1280 px the live plots are about 220 px wide: four legend entries in one row were cut and
  // five x labels ran together.
  mtp::TimePlot plot("v", "v [µm/s]");
  for (const char* name : {"v_x actual", "v_y actual", "v_x desired", "v_y desired"}) plot.addSeries(name, Qt::blue);
  plot.resize(900, 300);
  plot.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&plot));
  plot.plot()->replot();
  EXPECT_EQ(plot.plot()->legend->wrap(), 4) << "one row where it fits";
  plot.resize(220, 300);
  QApplication::processEvents();
  plot.plot()->replot();
  const int columns = plot.plot()->legend->wrap();
  EXPECT_LT(columns, 4);
  EXPECT_GE(columns, 1);
  EXPECT_LE(plot.plot()->xAxis->ticker()->tickCount(), 3) << "x labels run together";
  for (int i = 0; i < plot.plot()->legend->itemCount(); ++i) {
    QCPAbstractLegendItem* item = plot.plot()->legend->item(i);
    if (!item) continue;
    EXPECT_GE(item->outerRect().width(), item->minimumOuterSizeHint().width()) << "entry " << i << " cut";
    EXPECT_LE(item->outerRect().right(), plot.plot()->width()) << "entry " << i << " beyond the plot";
  }
}
