#include "mtp/widgets/MainWindow.h"

#include <gtest/gtest.h>

#include <qcustomplot.h>

#include <QComboBox>
#include <QLabel>
#include <QMap>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QTest>

#include "mtp/widgets/TimePlot.h"

TEST(MainWindow, OpensWithSimulationBadge) {
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  auto* badge = w.findChild<QLabel*>("modeBadge");
  ASSERT_NE(badge, nullptr);
  EXPECT_TRUE(badge->text().contains("SIMULATION"));
}

TEST(MainWindow, DesiredVelocityIsDashedAndDrawnAboveTheActual) {
  // "desired" was hidden under "actual": it is dashed and drawn after it (QCustomPlot paints a
  // layer's graphs in the order they were added).
  mtp::MainWindow w;
  QCustomPlot* plot = w.velocityPlot()->plot();
  ASSERT_EQ(plot->graphCount(), 4);
  for (int axis = 0; axis < 2; ++axis) {
    QCPGraph* actual = plot->graph(axis);
    QCPGraph* desired = plot->graph(axis + 2);
    EXPECT_TRUE(actual->name().contains("actual")) << actual->name().toStdString();
    EXPECT_TRUE(desired->name().contains("desired")) << desired->name().toStdString();
    EXPECT_EQ(actual->pen().style(), Qt::SolidLine);
    EXPECT_EQ(desired->pen().style(), Qt::DashLine);
    EXPECT_EQ(desired->pen().color(), actual->pen().color()) << "one colour per axis";
    EXPECT_EQ(desired->layer(), actual->layer());
    EXPECT_GT(desired->layer()->children().indexOf(desired), desired->layer()->children().indexOf(actual));
  }
}

TEST(MainWindow, PredictorPlotShowsOneQuantityNamedOnItsAxis) {
  // It overlaid d̄_x, d̄_y, ē_x and ē_y under a y label of "[µm]" alone.
  mtp::MainWindow w;
  mtp::TimePlot* p = w.predictorPlot();
  QCustomPlot* plot = p->plot();
  auto shown = [&] {
    QStringList names;
    for (int i = 0; i < plot->graphCount(); ++i)
      if (p->seriesShown(i)) names << plot->graph(i)->name();
    return names;
  };
  EXPECT_EQ(shown().size(), 2);
  EXPECT_TRUE(shown().join(' ').contains(QString::fromUtf8("ē_x"))) << shown().join(' ').toStdString();
  EXPECT_TRUE(plot->yAxis->label().startsWith(QString::fromUtf8("ē"))) << plot->yAxis->label().toStdString();
  EXPECT_TRUE(plot->yAxis->label().endsWith("[µm]"));
  auto* view = p->findChild<QComboBox*>("plotView");
  ASSERT_NE(view, nullptr);
  view->setCurrentIndex(1);
  EXPECT_EQ(shown().size(), 2);
  EXPECT_TRUE(shown().join(' ').contains(QString::fromUtf8("d̄_x"))) << shown().join(' ').toStdString();
  EXPECT_TRUE(plot->yAxis->label().startsWith(QString::fromUtf8("d̄"))) << plot->yAxis->label().toStdString();
  for (int i = 0; i < plot->graphCount(); ++i)
    EXPECT_EQ(plot->legend->hasItemWithPlottable(plot->graph(i)), p->seriesShown(i)) << i;
}

TEST(MainWindow, EveryMenuMnemonicIsUnique) {
  // "&Hardware" and "&Help" both took Alt+H: the first press opened Hardware, never Help.
  mtp::MainWindow w;
  auto mnemonic = [](const QString& text) {
    const int at = text.indexOf(QRegularExpression("&[^&]"));
    return at < 0 ? QChar() : text.at(at + 1).toLower();
  };
  auto checkUnique = [&](const QList<QAction*>& actions, const QString& where) {
    QMap<QChar, QString> seen;
    for (QAction* a : actions) {
      const QChar m = mnemonic(a->text());
      if (a->isSeparator() || m.isNull()) continue;
      EXPECT_FALSE(seen.contains(m)) << where.toStdString() << ": '" << a->text().toStdString() << "' and '"
                                     << seen.value(m).toStdString() << "' share Alt+" << QString(m).toStdString();
      seen.insert(m, a->text());
    }
  };
  checkUnique(w.menuBar()->actions(), "menu bar");
  for (QAction* top : w.menuBar()->actions())
    if (top->menu()) checkUnique(top->menu()->actions(), top->text());
}
