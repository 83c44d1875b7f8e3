// The first window must fit and stay usable at 1280 × 800 (issue 19, Legibility): it opened at
// 1697 px wide (the target dock's screen combo and the plots' button rows set the minimum).
#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QLabel>
#include <QTest>

#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/LivePlot.h"
#include "mtp/widgets/MainWindow.h"

TEST(MainWindow, FitsAndStaysUsableAt1280x800) {
  mtp::EStopState::application()->reset();
  mtp::MainWindow w;
  const QSize min = w.minimumSizeHint();
  EXPECT_LE(min.width(), 1280) << "minimum width " << min.width();
  EXPECT_LE(min.height(), 800 - 30) << "minimum height " << min.height();
  w.resize(1280, 770);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QApplication::processEvents();
  EXPECT_LE(w.width(), 1280);
  EXPECT_LE(w.height(), 800);
  // Nothing is clipped: every visible dock and plot gets at least its minimum, and each plot's title
  // has the room it asks for (it was cut at 1280 px).
  for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
    if (!d->isVisible()) continue;
    EXPECT_GE(d->width(), d->minimumSizeHint().width()) << d->objectName().toStdString();
    EXPECT_LE(d->mapTo(&w, QPoint(d->width(), 0)).x(), w.width()) << d->objectName().toStdString() << " clipped";
  }
  for (mtp::LivePlot* p : w.findChildren<mtp::LivePlot*>()) {
    const auto labels = p->findChildren<QLabel*>(QString(), Qt::FindDirectChildrenOnly);
    ASSERT_FALSE(labels.isEmpty());
    EXPECT_GE(labels.front()->width(), labels.front()->sizeHint().width())
        << p->objectName().toStdString() << " title cut";
  }
}
