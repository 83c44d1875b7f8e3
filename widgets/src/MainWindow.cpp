#include "mtp/widgets/MainWindow.h"

#include <QCloseEvent>
#include <QLabel>
#include <QSettings>
#include <QStatusBar>

namespace mtp {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("MTP Workbench"));
  setObjectName("MainWindow");
  auto* centre = new QLabel(tr("MTP Workbench — simulation"), this);
  centre->setAlignment(Qt::AlignCenter);
  setCentralWidget(centre);
  modeBadge_ = new QLabel(tr(" SIMULATION "), this);
  modeBadge_->setObjectName("modeBadge");
  modeBadge_->setStyleSheet("QLabel { background: #d98c00; color: black; font-weight: bold; }");
  statusBar()->addPermanentWidget(modeBadge_);
  resize(1280, 800);
  QSettings settings;
  restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
  restoreState(settings.value("mainWindow/state").toByteArray());
}

MainWindow::~MainWindow() = default;

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue("mainWindow/geometry", saveGeometry());
  settings.setValue("mainWindow/state", saveState());
  event->accept();
}

}  // namespace mtp
