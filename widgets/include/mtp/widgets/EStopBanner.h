#pragma once
// The e-stop control and indicator every window carries (calibration wizards, dialogs; the main
// window has the run panel's): a red "E-STOP (F1)" button that engages the application's latch, a
// "Reset e-stop" button (enabled while latched) and, while latched, a red line saying so. Shows
// the state of the EStopState it is given and follows it. GUI thread.

#include <QWidget>

class QLabel;
class QPushButton;

namespace mtp {

class EStopState;

/// E-stop button, reset button and latched indicator for one window (see the file comment).
class EStopBanner : public QWidget {
  Q_OBJECT
 public:
  /// `state` (not owned) must outlive the banner; `where` names the window in the latch's source.
  EStopBanner(EStopState* state, const QString& where, Qt::Orientation orientation = Qt::Horizontal,
              QWidget* parent = nullptr);

  /// The indicator's text ("" while not latched).
  QString statusText() const;

 private:
  void showState(bool latched);

  EStopState* state_;
  QLabel* status_;
  QPushButton* eStop_;
  QPushButton* reset_;
};

}  // namespace mtp
