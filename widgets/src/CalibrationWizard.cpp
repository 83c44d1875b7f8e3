#include "mtp/widgets/CalibrationWizard.h"

#include <qcustomplot.h>
#include <QAbstractButton>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <functional>

#include "mtp/GitHash.h"
#include "mtp/calib/CalibrationProfile.h"
#include "mtp/calib/CalibrationRunFile.h"
#include "mtp/calib/CalibrationRunner.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCodec.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/widgets/CalibrationWorker.h"
#include "mtp/widgets/EStopBanner.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/PlotLegend.h"
#include "mtp/widgets/ReportRenderer.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

/// A wizard page whose completeness is decided by the wizard.
class CalibrationWizardPage : public QWizardPage {
 public:
  explicit CalibrationWizardPage(std::function<bool()> complete) : complete_(std::move(complete)) {}
  bool isComplete() const override { return complete_(); }
  void refresh() { emit completeChanged(); }

 private:
  std::function<bool()> complete_;
};

namespace {

const char* stateText(CalibrationStepState s) {
  switch (s) {
    case CalibrationStepState::ToDo:
      return "to do";
    case CalibrationStepState::Running:
      return "running";
    case CalibrationStepState::Done:
      return "done";
    case CalibrationStepState::Failed:
      return "failed";
  }
  return "";
}
QColor stateColor(CalibrationStepState s) {
  switch (s) {
    case CalibrationStepState::ToDo:
      return QColor(120, 120, 120);
    case CalibrationStepState::Running:
      return QColor(30, 110, 220);
    case CalibrationStepState::Done:
      return QColor(20, 150, 60);
    case CalibrationStepState::Failed:
      return QColor(200, 40, 40);
  }
  return {};
}
QString titleFor(const std::string& kind) {
  if (kind == "camera_target") return QObject::tr("Camera & target");
  if (kind == "magnification") return QObject::tr("Optical magnification");
  if (kind == "friction") return QObject::tr("Friction threshold");
  if (kind == "sysid") return QObject::tr("System identification");
  if (kind == "coaxial") return QObject::tr("Principal point / coaxial check");
  return QString::fromStdString(kind);
}

QCustomPlot* makePlot(const CalibrationPlot& p) {
  auto* plot = new QCustomPlot;
  plot->setMinimumSize(420, 260);
  plot->plotLayout()->insertRow(0);
  plot->plotLayout()->addElement(0, 0, new QCPTextElement(plot, QString::fromStdString(p.title)));
  plot->xAxis->setLabel(QString::fromStdString(p.xLabel));
  plot->yAxis->setLabel(QString::fromStdString(p.yLabel));
  if (p.logX) {
    plot->xAxis->setScaleType(QCPAxis::stLogarithmic);
    plot->xAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  }
  static const QColor kColors[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44), QColor(214, 39, 40),
                                   QColor(148, 103, 189)};
  int i = 0;
  for (const auto& s : p.series) {
    auto* c = new QCPCurve(plot->xAxis, plot->yAxis);
    QVector<double> x(s.x.begin(), s.x.end()), y(s.y.begin(), s.y.end());
    c->setData(x, y);
    c->setName(QString::fromStdString(s.name));
    const QColor col = kColors[i++ % 5];
    c->setPen(QPen(col, 1.6));
    if (s.scatter) {
      c->setLineStyle(QCPCurve::lsNone);
      c->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, col, col, 6));
    }
  }
  placeLegendBelow(*plot, 3, p.series.size() > 1);
  plot->rescaleAxes();
  for (QCPAxis* ax : {plot->xAxis, plot->yAxis}) {
    if (ax->scaleType() == QCPAxis::stLogarithmic) continue;
    const QCPRange r = ax->range();
    const double pad = r.size() > 0 ? 0.06 * r.size() : 1.0;
    ax->setRange(r.lower - pad, r.upper + pad);
  }
  if (p.equalAspect) {
    // Same units per pixel on both axes: widen whichever axis is more compressed, about its centre.
    QObject::connect(plot, &QCustomPlot::afterLayout, plot, [plot] {
      const QRect r = plot->axisRect()->rect();
      if (r.width() <= 0 || r.height() <= 0) return;
      const double ux = plot->xAxis->range().size() / r.width();
      const double uy = plot->yAxis->range().size() / r.height();
      QCPAxis* widen = ux < uy ? plot->xAxis : plot->yAxis;
      const double units = std::max(ux, uy) * (ux < uy ? r.width() : r.height());
      const double c = widen->range().center();
      if (std::abs(widen->range().size() - units) > 1e-9 * units) widen->setRange(c - units / 2, c + units / 2);
    });
  }
  plot->replot();
  return plot;
}

}  // namespace

CalibrationWizard::CalibrationWizard(std::string kind, CalibrationRig& rig, nlohmann::json profile, QString profilePath,
                                     CalibrationSettings settings, QWidget* parent)
    : QWizard(parent),
      kind_(std::move(kind)),
      rig_(rig),
      profile_(std::move(profile)),
      profilePath_(std::move(profilePath)),
      runDir_(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/runs")),
      settings_(settings) {
  procedure_ = makeCalibration(kind_, rig_, settings_);
  worker_ = new CalibrationWorker(this);
  setWindowTitle(tr("Calibration — %1").arg(titleFor(kind_)));
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnStartPage, true);
  setOption(QWizard::HaveCustomButton1, true);
  setButtonText(QWizard::CustomButton1, tr("Retry"));
  setButtonText(QWizard::FinishButton, tr("Accept"));
  setMinimumSize(900, 620);

  // Side panel: the steps and their state, and the e-stop (the application's latch).
  eStop_ = EStopState::application();
  if (eStop_->latched()) rig_.engageEStop();  // before the first preflight reads it
  auto* side = new QWidget;
  side->setFixedWidth(190);
  auto* sl = new QVBoxLayout(side);
  sl->setContentsMargins(0, 0, 0, 0);
  steps_ = new QListWidget;
  steps_->setFocusPolicy(Qt::NoFocus);
  for (const char* s : {"1  Preflight", "2  Measure", "3  Results"}) steps_->addItem(QString::fromUtf8(s));
  sl->addWidget(steps_, 1);
  banner_ = new EStopBanner(eStop_, tr("wizard %1").arg(QString::fromStdString(kind_)), Qt::Vertical);
  sl->addWidget(banner_);
  setSideWidget(side);
  connect(eStop_, &EStopState::changed, this, &CalibrationWizard::onEStopChanged);

  // Preflight page.
  auto* pre = new CalibrationWizardPage([this] { return preflightOk_ && !worker_->busy() && !eStop_->latched(); });
  pre->setTitle(tr("%1 — preflight").arg(titleFor(kind_)));
  pre->setSubTitle(procedure_ ? QString::fromStdString(procedure_->title()) : tr("unknown calibration"));
  auto* pl = new QVBoxLayout(pre);
  auto* intro = new QLabel(tr("Nothing moves until every check below passes. Cancel stops the stage at any time."));
  intro->setWordWrap(true);
  pl->addWidget(intro);
  checks_ = new QListWidget;
  pl->addWidget(checks_, 1);
  preflightStatus_ = new QLabel;
  preflightStatus_->setWordWrap(true);
  pl->addWidget(preflightStatus_);
  setPage(PreflightPage, pre);

  // Measure page.
  auto* meas = new CalibrationWizardPage([this] { return measured_ && !worker_->busy(); });
  meas->setTitle(tr("%1 — measuring").arg(titleFor(kind_)));
  meas->setSubTitle(tr("The work runs off the GUI thread; Cancel or Back stops it and sets the drive to 0."));
  auto* ml = new QVBoxLayout(meas);
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  phase_ = new QLabel(tr("to do"));
  measureStatus_ = new QLabel;
  measureStatus_->setWordWrap(true);
  ml->addWidget(progress_);
  ml->addWidget(phase_);
  ml->addWidget(measureStatus_);
  ml->addStretch(1);
  setPage(MeasurePage, meas);

  // Results page.
  auto* res = new CalibrationWizardPage([this] { return report_.has_value(); });
  res->setTitle(tr("%1 — results").arg(titleFor(kind_)));
  res->setSubTitle(
      tr("Accept writes the result into the profile (the previous calibration stays restorable); "
         "Retry measures again."));
  res->setFinalPage(true);
  auto* rl = new QVBoxLayout(res);
  summary_ = new QPlainTextEdit;
  summary_->setReadOnly(true);
  summary_->setMaximumHeight(130);
  plots_ = new QTabWidget;
  resultStatus_ = new QLabel;
  resultStatus_->setWordWrap(true);
  // Operator and environment, for the report (and the next session's run file).
  auto* env = new QGroupBox(tr("Operator and environment (for the report)"));
  auto* ef = new QFormLayout(env);
  operator_ = new QLineEdit;
  operator_->setObjectName("operatorName");
  temperature_ = new QDoubleSpinBox;
  temperature_->setObjectName("temperatureC");
  temperature_->setRange(-51.0, 100.0);  // −51: "not entered"
  temperature_->setDecimals(1);
  temperature_->setSuffix(tr(" °C"));
  temperature_->setSpecialValueText(tr("not entered"));
  temperature_->setValue(-51.0);
  notes_ = new QLineEdit;
  notes_->setObjectName("notes");
  auto* exportButton = new QPushButton(tr("Export report…"));
  exportButton->setObjectName("exportReport");
  ef->addRow(tr("Operator"), operator_);
  ef->addRow(tr("Temperature"), temperature_);
  ef->addRow(tr("Notes"), notes_);
  ef->addRow(exportButton);
  connect(exportButton, &QPushButton::clicked, this, [this] {
    const QString out = QFileDialog::getSaveFileName(this, tr("Export calibration report"), QString(),
                                                     tr("PDF (*.pdf);;HTML (*.html)"));
    if (out.isEmpty()) return;
    if (const Status st = exportReport(out); !st.ok())
      QMessageBox::warning(this, tr("Export report"), QString::fromStdString(st.error().message));
  });
  rl->addWidget(summary_);
  rl->addWidget(plots_, 1);
  rl->addWidget(resultStatus_);
  rl->addWidget(env);
  setPage(ResultsPage, res);

  connect(worker_, &CalibrationWorker::preflightDone, this, &CalibrationWizard::onPreflightDone);
  connect(worker_, &CalibrationWorker::runDone, this, &CalibrationWizard::onRunDone);
  connect(worker_, &CalibrationWorker::progress, this, [this](double f, const QString& phase) {
    progress_->setValue(static_cast<int>(f * 1000));
    phase_->setText(phase);
  });
  connect(this, &QWizard::customButtonClicked, this, [this](int which) {
    if (which == QWizard::CustomButton1) retry();
  });
  connect(this, &QWizard::currentIdChanged, this, [this](int id) {
    if (auto* b = button(QWizard::CustomButton1)) b->setVisible(id == ResultsPage);
  });
  for (Page p : {PreflightPage, MeasurePage, ResultsPage}) setState(p, CalibrationStepState::ToDo);
}

CalibrationWizard* CalibrationWizard::simulated(std::string kind, const Setup& setup, const SimulationTruth& truth,
                                                QString profilePath, CalibrationSettings settings, QWidget* parent) {
  auto sim = std::make_unique<SimulatedRig>(setup, truth);
  auto* w = new CalibrationWizard(std::move(kind), sim->rig(), toJson(setup), std::move(profilePath), settings, parent);
  w->ownedSim_ = std::move(sim);
  w->setWindowTitle(w->windowTitle() + tr(" (simulation)"));
  return w;
}

CalibrationWizard* CalibrationWizard::onStage(std::string kind, std::shared_ptr<StageLinkDriver> driver,
                                              const Setup& setup, QString profilePath, CalibrationSettings settings,
                                              QWidget* parent) {
  driver->clearFaults();
  const QString device = QString::fromStdString(driver->describe());
  auto rig = std::make_unique<StageLinkRig>(std::move(driver), setup);
  auto* w = new CalibrationWizard(std::move(kind), rig->rig(), toJson(setup), std::move(profilePath), settings, parent);
  w->ownedStage_ = std::move(rig);
  w->setWindowTitle(w->windowTitle() + tr(" (StageLink stage)"));
  w->setToolTip(device);
  return w;
}

CalibrationWizard::~CalibrationWizard() {
  worker_->cancel();
  worker_->waitIdle();
  rig_.stop();
}

bool CalibrationWizard::busy() const { return worker_->busy(); }

void CalibrationWizard::waitIdle() { worker_->waitIdle(); }

void CalibrationWizard::cancelMeasurement() {
  worker_->cancel();
  worker_->waitIdle();
  rig_.stop();
}

QString CalibrationWizard::lastRunFile() const { return worker_->runFile(); }

CalibrationConditions CalibrationWizard::conditions() const {
  CalibrationConditions c;
  c.operatorName = operator_->text().trimmed().toStdString();
  if (temperature_->value() > temperature_->minimum()) c.temperatureC = temperature_->value();
  c.notes = notes_->text().trimmed().toStdString();
  return c;
}

void CalibrationWizard::setConditions(const CalibrationConditions& c) {
  operator_->setText(QString::fromStdString(c.operatorName));
  temperature_->setValue(std::isfinite(c.temperatureC) ? c.temperatureC : temperature_->minimum());
  notes_->setText(QString::fromStdString(c.notes));
}

Status CalibrationWizard::exportReport(const QString& path) const {
  const QString run = lastRunFile();
  if (run.isEmpty()) return Status::fail(WorkbenchErrc::NoSession, "no measurement recorded yet: nothing to report");
  QString format = QFileInfo(path).suffix().toLower();
  if (format == QLatin1String("htm")) format = QStringLiteral("html");
  if (format != QLatin1String("pdf") && format != QLatin1String("html"))
    return Status::fail(WorkbenchErrc::ReportFormat,
                        "the report file must end in .pdf or .html, got '" + path.toStdString() + "'");
  ReportOptions options;
  options.conditions = conditions();
  return ReportRenderer::exportRun(run, format, path, options);
}

void CalibrationWizard::onEStopChanged(bool latched) {
  if (latched) {
    // Any thread may latch the rig; its worker's next drive() stops the stage, and the cancel ends
    // the procedure (abort: drive 0) without blocking this thread.
    rig_.engageEStop();
    worker_->cancel();
  } else {
    rig_.resetEStop();  // the worker is idle or ending: a reset is an explicit operator action
  }
  // The preflight's "e-stop reset" check shows the new state.
  if (currentId() == PreflightPage) {
    if (worker_->busy())
      QTimer::singleShot(50, this, [this] { onEStopChanged(eStop_->latched()); });
    else
      startPreflight();
  }
}

QString CalibrationWizard::recordedText() const {
  if (!worker_->runFileError().isEmpty()) return tr("Not recorded: %1").arg(worker_->runFileError());
  if (worker_->runFile().isEmpty()) return {};
  return tr("Session recorded in %1").arg(worker_->runFile());
}

void CalibrationWizard::setState(Page page, CalibrationStepState s) {
  states_[page] = s;
  if (QListWidgetItem* it = steps_->item(page)) {
    static const char* kNames[] = {"1  Preflight", "2  Measure", "3  Results"};
    it->setText(QString::fromUtf8(kNames[page]) + QStringLiteral("\n     ") + tr(stateText(s)));
    it->setForeground(stateColor(s));
  }
}

void CalibrationWizard::initializePage(int id) {
  closing_ = false;
  QWizard::initializePage(id);
  if (id == PreflightPage) startPreflight();
  if (id == MeasurePage) startMeasurement();
  if (id == ResultsPage) showResults();
}

void CalibrationWizard::cleanupPage(int id) {
  // Back: the page being left is reset; the page returned to restarts cleanly. (Not when closing.)
  if (closing_) {
    cancelMeasurement();
    QWizard::cleanupPage(id);
    return;
  }
  if (id == MeasurePage) {
    cancelMeasurement();
    measured_ = false;
    setState(MeasurePage, CalibrationStepState::ToDo);
    progress_->setValue(0);
    phase_->setText(tr("to do"));
    QTimer::singleShot(0, this, [this] { startPreflight(); });
  }
  if (id == ResultsPage) {
    report_.reset();
    setState(ResultsPage, CalibrationStepState::ToDo);
    QTimer::singleShot(0, this, [this] { startMeasurement(); });
  }
  QWizard::cleanupPage(id);
}

void CalibrationWizard::startPreflight() {
  if (!procedure_) {
    preflightStatus_->setText(tr("Unknown calibration '%1'.").arg(QString::fromStdString(kind_)));
    setState(PreflightPage, CalibrationStepState::Failed);
    return;
  }
  if (worker_->busy()) return;
  preflightOk_ = false;
  checks_->clear();
  preflightStatus_->setText(tr("Checking…"));
  setState(PreflightPage, CalibrationStepState::Running);
  worker_->startPreflight(procedure_.get());
  static_cast<CalibrationWizardPage*>(page(PreflightPage))->refresh();
}

void CalibrationWizard::onPreflightDone() {
  checks_->clear();
  for (const auto& c : worker_->checks()) {
    auto* it = new QListWidgetItem(QString::fromUtf8(c.ok ? "✔  " : "✘  ") + QString::fromStdString(c.name) + " — " +
                                   QString::fromStdString(c.message));
    it->setForeground(c.ok ? QColor(20, 150, 60) : QColor(200, 40, 40));
    checks_->addItem(it);
  }
  const std::string failed = failedChecks(worker_->checks());
  preflightOk_ = failed.empty() && !worker_->checks().empty();
  preflightStatus_->setText(preflightOk_ ? tr("All checks passed: Next starts the measurement.")
                                         : tr("Fix the failing checks, then go Back and Next to check again."));
  setState(PreflightPage, preflightOk_ ? CalibrationStepState::Done : CalibrationStepState::Failed);
  static_cast<CalibrationWizardPage*>(page(PreflightPage))->refresh();
}

void CalibrationWizard::startMeasurement() {
  if (!procedure_ || worker_->busy()) return;
  measured_ = false;
  report_.reset();
  progress_->setValue(0);
  phase_->setText(tr("starting…"));
  measureStatus_->clear();
  if (eStop_->latched()) {
    rig_.engageEStop();
    measureStatus_->setText(tr("E-STOP LATCHED: nothing moves. Reset the e-stop, then go Back to the preflight."));
    setState(MeasurePage, CalibrationStepState::Failed);
    static_cast<CalibrationWizardPage*>(page(MeasurePage))->refresh();
    return;
  }
  setState(MeasurePage, CalibrationStepState::Running);
  // Every session is recorded: the run file is opened by the worker before anything moves.
  if (!QDir().mkpath(runDir_)) {
    measureStatus_->setText(
        tr("Cannot create the run folder %1: nothing measured (every session is recorded).").arg(runDir_));
    setState(MeasurePage, CalibrationStepState::Failed);
    return;
  }
  CalibrationRecording rec;
  rec.file = calibrationRunFileName(runDir_.toStdString(), kind_);
  rec.info = CalibrationRunInfo{kind_,        rig_.pacing() == RigPacing::Simulated, "wizard",    MTP_VERSION,
                                MTP_GIT_HASH, calibrationSettingsJson(settings_),    conditions()};
  rec.setup = rig_.setup();
  if (auto held = ProfileCodec::decode(profile_); held)
    rec.setup = std::move(*held);  // as the wizard holds it (with its records)
  worker_->startRun(procedure_.get(), std::move(rec));
  static_cast<CalibrationWizardPage*>(page(MeasurePage))->refresh();
}

void CalibrationWizard::onRunDone(bool ok) {
  const auto& r = worker_->result();
  if (ok && r && r->ok()) {
    report_ = r->value();
    measured_ = true;
    progress_->setValue(1000);
    phase_->setText(tr("done"));
    measureStatus_->setText(tr("Finished: Next shows the results."));
    setState(MeasurePage, CalibrationStepState::Done);
  } else {
    measured_ = false;
    QString why = r && !r->ok() ? QString::fromStdString(r->error().name() + ": " + r->error().message) : tr("failed");
    if (eStop_->latched()) why = tr("E-STOP (%1)").arg(why);
    measureStatus_->setText(
        tr("Stopped — %1. The stage is stopped (drive 0). Back restarts from the preflight.").arg(why) +
        QStringLiteral("\n") + recordedText());
    setState(MeasurePage, CalibrationStepState::Failed);
  }
  static_cast<CalibrationWizardPage*>(page(MeasurePage))->refresh();
}

void CalibrationWizard::showResults() {
  summary_->clear();
  while (plots_->count() > 0) {
    QWidget* w = plots_->widget(0);
    plots_->removeTab(0);
    delete w;
  }
  if (!report_) return;
  QStringList lines;
  for (const auto& l : report_->summary) lines << QString::fromStdString(l);
  summary_->setPlainText(lines.join('\n'));
  for (const auto& p : report_->plots) plots_->addTab(makePlot(p), QString::fromStdString(p.title));
  resultStatus_->setText((report_->profileValues.empty()
                              ? tr("A check: Accept records nothing in the profile.")
                              : tr("Accept writes: %1").arg(QString::fromStdString(report_->profileValues.dump()))) +
                         QStringLiteral("\n") + recordedText());
  setState(ResultsPage, CalibrationStepState::ToDo);  // awaiting Accept / Retry
  static_cast<CalibrationWizardPage*>(page(ResultsPage))->refresh();
}

void CalibrationWizard::retry() {
  if (currentId() != ResultsPage) return;
  back();  // cleanupPage(ResultsPage) restarts the measurement
}

bool CalibrationWizard::acceptResult() {
  if (!report_) return false;
  if (report_->profileValues.empty()) {
    setState(ResultsPage, CalibrationStepState::Done);
    return true;
  }
  nlohmann::json doc = profile_;
  try {
    auto rec = acceptCalibration(doc, *report_, "wizard", rig_.pacing() == RigPacing::Simulated);
    if (!rec) {
      resultStatus_->setText(tr("Not saved: %1").arg(QString::fromStdString(rec.error().message)));
      setState(ResultsPage, CalibrationStepState::Failed);
      return false;
    }
    // Never accepted and thrown away: the built-in profile has no file, so ask for one first.
    QString path = profilePath_;
    if (path.isEmpty()) {
      path = saveAs_ ? saveAs_()
                     : QFileDialog::getSaveFileName(this, tr("Save the calibrated profile as"),
                                                    QDir::home().filePath(QStringLiteral("profile.json")),
                                                    tr("Profiles (*.json)"));
      if (path.isEmpty()) {
        resultStatus_->setText(
            tr("Not saved: the built-in profile has no file — Accept again and choose where to "
               "save the calibrated profile."));
        return false;
      }
    }
    saveProfile(path.toStdString(), doc);
    profilePath_ = path;
    profile_ = std::move(doc);
    accepted_ = *rec;
  } catch (const ConfigError& e) {
    resultStatus_->setText(tr("Not saved: %1").arg(QString::fromUtf8(e.what())));
    setState(ResultsPage, CalibrationStepState::Failed);
    return false;
  }
  setState(ResultsPage, CalibrationStepState::Done);
  emit calibrationAccepted(QString::fromStdString(accepted_->id));
  return true;
}

bool CalibrationWizard::validateCurrentPage() {
  if (eStop_->latched() && currentId() == PreflightPage) return false;  // nothing moves while latched
  if (currentId() == ResultsPage) return acceptResult();
  return QWizard::validateCurrentPage();
}

void CalibrationWizard::reject() {
  closing_ = true;
  cancelMeasurement();  // Cancel always leaves the hardware safe
  QWizard::reject();
}

void CalibrationWizard::done(int result) {
  closing_ = true;
  if (result != QDialog::Accepted) cancelMeasurement();
  QWizard::done(result);
}

}  // namespace mtp
