#pragma once
// The workbench main window: docks for the camera view, plots, run panel and parameters
// (issue "workbench GUI"). GUI thread only: it paints and reacts; workers do the rest.

#include <QMainWindow>

class QLabel;

namespace mtp {

/// Top-level window of mtp-workbench; geometry and dock state persist through QSettings.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  QLabel* modeBadge_ = nullptr;
};

}  // namespace mtp
