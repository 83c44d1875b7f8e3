#include "mtp/widgets/RunPanel.h"

#include "mtp/widgets/EStopShortcut.h"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLimits.h"
#include "mtp/command/PathLoader.h"

namespace mtp {

RunPanel::RunPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("runPanel");
  profile_ = new QLineEdit(this);
  profile_->setReadOnly(true);
  auto* profileButton = new QPushButton(tr("…"), this);
  profileButton->setToolTip(tr("load a profile"));
  connect(profileButton, &QPushButton::clicked, this, &RunPanel::loadProfileRequested);

  pathCombo_ = new QComboBox(this);
  pathCombo_->setObjectName("pathCombo");
  pathCombo_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  pathCombo_->setMinimumContentsLength(10);
  pathCombo_->addItems(builtinPaths());
  auto* browse = new QPushButton(tr("Load…"), this);
  browse->setToolTip(tr("CSV (t_s, x_um, y_um[, theta_rad]) or G-code (.nc .gcode .ngc .tap)"));
  connect(browse, &QPushButton::clicked, this, &RunPanel::browsePath);
  connect(pathCombo_, &QComboBox::textActivated, this, [this](const QString& t) { selectPath(t); });
  pathInfo_ = new QLabel(this);
  pathInfo_->setObjectName("pathInfo");
  pathInfo_->setWordWrap(true);
  preview_ = new QCustomPlot(this);
  preview_->setMinimumHeight(110);
  preview_->setMaximumHeight(150);
  preview_->addGraph();
  preview_->xAxis->setTickLabels(false);
  preview_->yAxis->setTickLabels(false);
  new QCPCurve(preview_->xAxis, preview_->yAxis);

  protocol_ = new QComboBox(this);
  protocol_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  protocol_->setMinimumContentsLength(10);
  protocol_->addItem(tr("hybrid"), int(CommandProtocol::Hybrid));
  protocol_->addItem(tr("digital code"), int(CommandProtocol::DigitalCode));
  vision_ = new QComboBox(this);
  vision_->setObjectName("visionCombo");
  vision_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  vision_->setMinimumContentsLength(10);
  vision_->addItem(tr("render (synthetic camera + estimator)"), int(VisionMode::Render));
  vision_->addItem(tr("model (truth + estimator noise)"), int(VisionMode::Model));
  vision_->addItem(tr("ideal (1 kHz, no delay)"), int(VisionMode::Ideal));
  visionHz_ = new QDoubleSpinBox(this);
  visionHz_->setObjectName("visionHz");
  visionHz_->setRange(0.1, 1000);
  visionHz_->setDecimals(2);
  visionHz_->setValue(60);
  visionHz_->setSuffix(" Hz");
  latencyMs_ = new QDoubleSpinBox(this);
  latencyMs_->setRange(0, 5000);
  latencyMs_->setDecimals(1);
  latencyMs_->setValue(16.7);
  latencyMs_->setSuffix(" ms");

  start_ = new QPushButton(tr("Start"), this);
  start_->setObjectName("startButton");
  pause_ = new QPushButton(tr("Pause"), this);
  pause_->setObjectName("pauseButton");
  stop_ = new QPushButton(tr("Stop"), this);
  stop_->setObjectName("stopButton");
  eStop_ = new QPushButton(tr("E-STOP (%1)").arg(EStopShortcut::keyText()), this);
  eStop_->setObjectName("eStopButton");
  eStop_->setMinimumHeight(44);
  eStop_->setStyleSheet("QPushButton { background: #c00000; color: white; font-weight: bold; font-size: 13pt; }");
  eStop_->setToolTip(tr("drive to zero now; latched until reset. Always enabled."));
  resetEStop_ = new QPushButton(tr("Reset e-stop"), this);
  resetEStop_->setObjectName("resetEStopButton");
  resetEStop_->setEnabled(false);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("runProgress");
  progress_->setRange(0, 1000);
  progress_->setFormat("%p %");
  eta_ = new QLabel(tr("idle"), this);
  eta_->setObjectName("etaLabel");
  lastRun_ = new QLabel(this);
  lastRun_->setObjectName("lastRunLabel");
  lastRun_->setWordWrap(true);
  lastRun_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  lastRun_->hide();

  connect(start_, &QPushButton::clicked, this, &RunPanel::startRequested);
  connect(pause_, &QPushButton::clicked, this, [this] {
    if (state_ == RunState::Paused)
      emit resumeRequested();
    else
      emit pauseRequested();
  });
  connect(stop_, &QPushButton::clicked, this, &RunPanel::stopRequested);
  connect(eStop_, &QPushButton::clicked, this, &RunPanel::eStopRequested);
  connect(resetEStop_, &QPushButton::clicked, this, &RunPanel::resetEStopRequested);

  auto* form = new QFormLayout;
  auto* profileRow = new QHBoxLayout;
  profileRow->addWidget(profile_, 1);
  profileRow->addWidget(profileButton);
  form->addRow(tr("Profile"), profileRow);
  auto* pathRow = new QHBoxLayout;
  pathRow->addWidget(pathCombo_, 1);
  pathRow->addWidget(browse);
  form->addRow(tr("Path"), pathRow);
  form->addRow(preview_);
  form->addRow(pathInfo_);
  form->addRow(tr("Protocol"), protocol_);
  form->addRow(tr("Vision"), vision_);
  form->addRow(tr("f_V.B."), visionHz_);
  form->addRow(tr("Latency"), latencyMs_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(start_);
  buttons->addWidget(pause_);
  buttons->addWidget(stop_);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addLayout(buttons);
  layout->addWidget(progress_);
  layout->addWidget(eta_);
  layout->addWidget(lastRun_);
  layout->addWidget(eStop_);
  layout->addWidget(resetEStop_);
  layout->addStretch(1);

  selectPath("hysteresis");
  showProgress(RunProgress{});
}

QStringList RunPanel::builtinPaths() {
  QStringList names;
  for (const std::string& n : builtinPathNames()) names << QString::fromStdString(n);
  return names;
}

Result<PathPlan> RunPanel::builtinPath(const QString& name) { return mtp::builtinPath(name.toStdString()); }

bool RunPanel::selectPath(const QString& nameOrFile) {
  Result<PathPlan> plan = builtinPaths().contains(nameOrFile)
                              ? builtinPath(nameOrFile)
                              : loadPathFile(std::filesystem::path(nameOrFile.toStdString()));
  if (!plan) {
    pathInfo_->setText(tr("<span style='color:#c00000'>%1</span>").arg(QString::fromStdString(plan.error().message)));
    limitsOk_ = false;
    start_->setEnabled(false);
    return false;
  }
  path_ = plan->relativeToStart();
  const QString label = builtinPaths().contains(nameOrFile) ? nameOrFile : QFileInfo(nameOrFile).fileName();
  if (pathCombo_->findText(label) < 0) pathCombo_->addItem(label);
  pathCombo_->setCurrentText(label);
  updatePreview();
  emit pathChanged(path_);
  return true;
}

void RunPanel::setLimits(const PathLimits& limits) {
  limits_ = limits;
  updatePreview();
}

void RunPanel::updatePreview() {
  auto* curve = qobject_cast<QCPCurve*>(preview_->plottable(1));
  QVector<double> t, x, y;
  for (const PathPoint& p : path_.points) {
    t.push_back(p.tS);
    x.push_back(p.xUm);
    y.push_back(p.yUm);
  }
  if (curve) curve->setData(t, x, y, true);
  preview_->rescaleAxes();
  preview_->replot();
  const Status limits = checkPathLimits(path_, limits_);
  limitsOk_ = limits.ok();
  const QString summary = tr("%1 points, %2 mm, %3 s")
                              .arg(path_.points.size())
                              .arg(path_.lengthUm() / 1000.0, 0, 'f', 2)
                              .arg(path_.durationS(), 0, 'f', 1);
  pathInfo_->setText(limitsOk_ ? tr("%1 — within limits").arg(summary)
                               : tr("%1 — <span style='color:#c00000'>%2</span>")
                                     .arg(summary, QString::fromStdString(limits.error().message)));
  showProgress(last_);
}

void RunPanel::browsePath() {
  const QString file = QFileDialog::getOpenFileName(this, tr("Load path"), QString(),
                                                    tr("Paths (*.csv *.nc *.gcode *.ngc *.tap);;All files (*)"));
  if (!file.isEmpty()) selectPath(file);
}

RunConfig RunPanel::config(const RunConfig& base) const {
  RunConfig c = base;
  c.path = path_;
  c.protocol = CommandProtocol(protocol_->currentData().toInt());
  c.vision = VisionMode(vision_->currentData().toInt());
  c.visionHz = visionHz_->value();
  c.latencyS = latencyMs_->value() / 1000.0;
  c.safety.path = limits_;
  c.pacing = Pacing::RealTime;
  return c;
}

void RunPanel::setProfileName(const QString& name) { profile_->setText(name); }

void RunPanel::setConnecting(const QString& source) {
  connecting_ = source;
  showProgress(last_);
}

void RunPanel::showProgress(const RunProgress& p) {
  last_ = p;
  state_ = p.state;
  const bool active = p.state == RunState::Running || p.state == RunState::Paused;
  const bool connecting = !connecting_.isEmpty();
  start_->setEnabled(!active && !connecting && !latched_ && limitsOk_);
  pause_->setEnabled(active);
  pause_->setText(p.state == RunState::Paused ? tr("Resume") : tr("Pause"));
  stop_->setEnabled(active || connecting);  // while connecting: cancels the start
  eStop_->setEnabled(true);                 // always
  if (connecting) {
    eta_->setText(tr("connecting to camera %1 …").arg(connecting_));
    return;
  }
  progress_->setValue(int(std::lround(1000 * std::clamp(p.fractionDone, 0.0, 1.0))));
  QString text = QString::fromStdString(toString(p.state));
  if (active) text += tr(" — %1 s elapsed, ETA %2 s").arg(p.elapsedS, 0, 'f', 1).arg(p.etaS, 0, 'f', 1);
  for (const Fault f : p.faults) text += tr(" — fault: %1").arg(QString::fromStdString(toString(f)));
  eta_->setText(text);
}

void RunPanel::setLastRun(const QString& summary) {
  lastRun_->setText(summary.isEmpty() ? QString() : tr("last run: %1").arg(summary));
  lastRun_->setVisible(!summary.isEmpty());
}

void RunPanel::setEStopLatched(bool latched) {
  latched_ = latched;
  eStop_->setText(latched ? tr("E-STOP LATCHED (%1)").arg(EStopShortcut::keyText())
                          : tr("E-STOP (%1)").arg(EStopShortcut::keyText()));
  resetEStop_->setEnabled(latched);
  showProgress(last_);
}

}  // namespace mtp
