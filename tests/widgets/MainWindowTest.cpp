#include "mtp/widgets/MainWindow.h"

#include <gtest/gtest.h>

#include <QLabel>
#include <QTest>

TEST(MainWindow, OpensWithSimulationBadge) {
  mtp::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  auto* badge = w.findChild<QLabel*>("modeBadge");
  ASSERT_NE(badge, nullptr);
  EXPECT_TRUE(badge->text().contains("SIMULATION"));
}
