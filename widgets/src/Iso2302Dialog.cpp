#include "mtp/widgets/Iso2302Dialog.h"

#include <QComboBox>
#include <QDesktopServices>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QUrl>
#include <QVBoxLayout>

#include "mtp/analysis/AnalysisErrc.h"
#include "mtp/runtime/RunRecorder.h"
#include "mtp/widgets/EStopBanner.h"
#include "mtp/widgets/EStopState.h"
#include "mtp/widgets/ReportRenderer.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

Iso2302Dialog::Iso2302Dialog(RunController* controller, std::function<RunConfig()> baseConfig, QWidget* parent)
    : QDialog(parent), controller_(controller), baseConfig_(std::move(baseConfig)) {
  setObjectName("iso2302Dialog");
  setWindowTitle(tr("ISO 230-2 positioning test"));
  auto* intro = new QLabel(
      tr("Bidirectional positioning test of one axis (ISO 230-2): each target is approached n times from "
         "below (↑) and from above (↓), after an overrun beyond the end targets; the deviation is measured by "
         "the vision sensor over the last half of each dwell. Positions from the run's start."),
      this);
  intro->setWordWrap(true);

  axis_ = new QComboBox(this);
  axis_->setObjectName("isoAxis");
  axis_->addItem(tr("X"), 0);
  axis_->addItem(tr("Y"), 1);
  targets_ = new QLineEdit(QStringLiteral("0, 500, 1000, 1500, 2000"), this);
  targets_->setObjectName("isoTargets");
  targets_->setToolTip(tr("Target positions P_i in µm, comma separated (at least 2)"));
  repeats_ = new QSpinBox(this);
  repeats_->setObjectName("isoRepeats");
  repeats_->setRange(2, 50);
  repeats_->setValue(5);
  repeats_->setSuffix(tr(" approaches per direction"));
  speed_ = new QDoubleSpinBox(this);
  speed_->setObjectName("isoSpeed");
  speed_->setRange(1, 100000);
  speed_->setDecimals(0);
  speed_->setValue(1000);
  speed_->setSuffix(tr(" µm/s"));
  overrun_ = new QDoubleSpinBox(this);
  overrun_->setObjectName("isoOverrun");
  overrun_->setRange(1, 100000);
  overrun_->setDecimals(0);
  overrun_->setValue(100);
  overrun_->setSuffix(tr(" µm"));
  dwell_ = new QDoubleSpinBox(this);
  dwell_->setObjectName("isoDwell");
  dwell_->setRange(0.05, 60);
  dwell_->setDecimals(2);
  dwell_->setValue(1.0);
  dwell_->setSuffix(tr(" s"));
  scaleU_ = new QDoubleSpinBox(this);
  scaleU_->setObjectName("isoScaleU");
  scaleU_->setRange(0, 0.1);
  scaleU_->setDecimals(6);
  scaleU_->setSingleStep(1e-5);
  deviceU_ = new QDoubleSpinBox(this);
  deviceU_->setObjectName("isoDeviceU");
  deviceU_->setRange(0, 100);
  deviceU_->setDecimals(3);
  deviceU_->setSuffix(tr(" µm"));
  duration_ = new QLabel(this);
  duration_->setObjectName("isoDuration");
  duration_->setWordWrap(true);

  auto* planBox = new QGroupBox(tr("Test"), this);
  auto* form = new QFormLayout(planBox);
  form->addRow(tr("Axis"), axis_);
  form->addRow(tr("Targets [µm]"), targets_);
  form->addRow(tr("Repeats"), repeats_);
  form->addRow(tr("Approach: traverse speed"), speed_);
  form->addRow(tr("Approach: overrun beyond the ends"), overrun_);
  form->addRow(tr("Dwell at each stop"), dwell_);
  form->addRow(tr("Instrument: scale u (relative)"), scaleU_);
  form->addRow(tr("Instrument: position u"), deviceU_);
  form->addRow(duration_);

  bar_ = new QProgressBar(this);
  bar_->setObjectName("isoProgress");
  bar_->setRange(0, 1);
  bar_->setValue(0);
  progressLabel_ = new QLabel(tr("not started"), this);
  progressLabel_->setObjectName("isoProgressText");
  result_ = new QLabel(this);
  result_->setObjectName("isoResult");
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  start_ = new QPushButton(tr("Start test"), this);
  start_->setObjectName("isoStart");
  stop_ = new QPushButton(tr("Stop test"), this);
  stop_->setObjectName("isoStop");
  export_ = new QPushButton(tr("Export report…"), this);
  export_->setObjectName("isoExport");
  open_ = new QPushButton(tr("Open report"), this);
  open_->setObjectName("isoOpenReport");
  auto* buttons = new QDialogButtonBox(this);
  buttons->addButton(start_, QDialogButtonBox::ActionRole);
  buttons->addButton(stop_, QDialogButtonBox::ActionRole);
  buttons->addButton(export_, QDialogButtonBox::ActionRole);
  buttons->addButton(open_, QDialogButtonBox::ActionRole);
  buttons->addButton(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &Iso2302Dialog::reject);

  auto* layout = new QVBoxLayout(this);
  EStopState* eStop = controller_->eStopState();
  layout->addWidget(new EStopBanner(eStop, tr("ISO 230-2 test"), Qt::Horizontal, this));
  layout->addWidget(intro);
  layout->addWidget(planBox);
  layout->addWidget(bar_);
  layout->addWidget(progressLabel_);
  layout->addWidget(result_, 1);
  layout->addWidget(buttons);

  connect(start_, &QPushButton::clicked, this, [this] {
    if (Status s = startTest(); !s)
      QMessageBox::warning(this, windowTitle(), QString::fromStdString(s.error().message));
  });
  connect(stop_, &QPushButton::clicked, this, &Iso2302Dialog::stopTest);
  connect(export_, &QPushButton::clicked, this, [this] {
    const QString out =
        QFileDialog::getSaveFileName(this, tr("Export ISO 230-2 report"), QString(), tr("PDF (*.pdf);;HTML (*.html)"));
    if (out.isEmpty()) return;
    if (Status st = exportReport(out); !st.ok())
      QMessageBox::warning(this, tr("Export report"), QString::fromStdString(st.error().message));
  });
  connect(open_, &QPushButton::clicked, this, [this] {
    const QFileInfo run(runFile_);
    const QString html = run.absolutePath() + QLatin1Char('/') + run.completeBaseName() + QStringLiteral(".html");
    if (Status st = exportReport(html); !st.ok()) {
      QMessageBox::warning(this, tr("Open report"), QString::fromStdString(st.error().message));
      return;
    }
    if (!QDesktopServices::openUrl(QUrl::fromLocalFile(html)))
      QMessageBox::information(this, tr("Open report"), tr("The report is %1 (no viewer opened it).").arg(html));
  });
  connect(controller_, &RunController::ticksDrained, this, &Iso2302Dialog::onTicks);
  connect(controller_, &RunController::runEnded, this, &Iso2302Dialog::onEnded);
  connect(eStop, &EStopState::changed, this, &Iso2302Dialog::updateButtons);
  // The cycle's length as the fields change (the procedure's own check, no run).
  auto planChanged = [this] {
    auto p = plan();
    if (!p) {
      duration_->setText(QString::fromStdString(p.error().message));
      return;
    }
    auto proc = Iso2302Procedure::create(*p, baseConfig_());
    duration_->setText(proc ? tr("%1 stops, about %2 s").arg(proc->cycle().size()).arg(proc->durationS(), 0, 'f', 0)
                            : QString::fromStdString(proc.error().message));
  };
  connect(axis_, &QComboBox::currentIndexChanged, this, planChanged);
  connect(targets_, &QLineEdit::textChanged, this, planChanged);
  for (QDoubleSpinBox* b : {speed_, overrun_, dwell_}) connect(b, &QDoubleSpinBox::valueChanged, this, planChanged);
  connect(repeats_, &QSpinBox::valueChanged, this, planChanged);
  planChanged();
  updateButtons();
}

Iso2302Dialog::~Iso2302Dialog() {
  if (running_ && controller_) controller_->stop();  // the record hook no longer finds this dialog
}

Result<Iso2302Plan> Iso2302Dialog::plan() const {
  Iso2302Plan p;
  p.axis = axis_->currentData().toInt();
  for (const QString& part : targets_->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    bool ok = false;
    const double v = part.trimmed().toDouble(&ok);
    if (!ok)
      return Result<Iso2302Plan>::fail(AnalysisErrc::Iso230Input,
                                       "targets: '" + part.trimmed().toStdString() + "' is not a number (µm)");
    p.targetsUm.push_back(v);
  }
  p.repeats = repeats_->value();
  p.speedUmS = speed_->value();
  p.overrunUm = overrun_->value();
  p.dwellS = dwell_->value();
  p.instrument = {scaleU_->value(), deviceU_->value()};
  return p;
}

void Iso2302Dialog::setPlan(const Iso2302Plan& p) {
  axis_->setCurrentIndex(p.axis == 1 ? 1 : 0);
  QStringList t;
  for (double v : p.targetsUm) t << QString::number(v, 'g', 10);
  targets_->setText(t.join(QStringLiteral(", ")));
  repeats_->setValue(p.repeats);
  speed_->setValue(p.speedUmS);
  overrun_->setValue(p.overrunUm);
  dwell_->setValue(p.dwellS);
  scaleU_->setValue(p.instrument.scaleRel);
  deviceU_->setValue(p.instrument.deviceUm);
}

Status Iso2302Dialog::startTest() {
  if (running_) return Status::fail(WorkbenchErrc::RunActive, "the test is running");
  if (!controller_) return Status::fail(WorkbenchErrc::NoSession, "the main window is closing");
  auto p = plan();
  if (!p) return p.error();
  auto proc = Iso2302Procedure::create(*p, baseConfig_());
  if (!proc) return proc.error();
  procedure_.emplace(std::move(proc).value());
  outcome_.reset();
  emit testStarting(procedure_->config());
  RunRecording rec;
  rec.kind = "iso230_2";
  rec.parameters = procedure_->parameters("mtp-workbench");
  rec.beforeFinish = [self = QPointer<Iso2302Dialog>(this)](RunRecorder& r, const RunSummary& s) {
    if (self) self->recordOutcome(r, s);
  };
  if (Status s = controller_->start(procedure_->config(), std::move(rec)); !s) {
    procedure_.reset();
    return s;
  }
  running_ = true;
  runFile_ = controller_->lastRunFile();
  result_->clear();
  showProgress();
  updateButtons();
  return Ok{};
}

void Iso2302Dialog::stopTest() {
  if (!running_ || !controller_) return;
  controller_->recordEvent("iso230_stop", "operator stopped the test");
  controller_->stop();
}

void Iso2302Dialog::reject() {
  if (running_) {
    const auto answer = QMessageBox::question(this, windowTitle(), tr("Stop the running test?"));
    if (answer != QMessageBox::Yes) return;
    stopTest();
  }
  QDialog::reject();
}

void Iso2302Dialog::onTicks(const std::vector<TickSample>& ticks) {
  if (!running_ || !procedure_) return;
  for (const TickSample& t : ticks) procedure_->onTick(t);
  showProgress();
}

void Iso2302Dialog::recordOutcome(RunRecorder& recorder, const RunSummary& summary) {
  if (!running_ || !procedure_) return;
  outcome_ = procedure_->finish(summary);
  nlohmann::json final = procedure_->parameters("mtp-workbench");
  final["iso230_2"] = outcome_->record;
  recorder.setFinalParameters(std::move(final));
  recorder.onEvent("iso230_result", outcome_->json.dump());
}

void Iso2302Dialog::onEnded() {
  if (!running_) return;
  running_ = false;
  if (!outcome_) {  // the record had no hook call (cannot happen with a recorded run): say so
    Iso2302Outcome o;
    o.error = "the run ended without a record";
    outcome_ = o;
  }
  showProgress();
  result_->setText(resultText());
  updateButtons();
  emit testFinished();
}

Iso2302Progress Iso2302Dialog::progress() const { return procedure_ ? procedure_->progress() : Iso2302Progress{}; }

QString Iso2302Dialog::progressText() const {
  if (!procedure_) return tr("not started");
  const Iso2302Progress p = procedure_->progress();
  const QString stop = tr("stop %1 of %2").arg(std::min(p.reached + 1, p.stops)).arg(p.stops);
  const QString where = p.target < 0
                            ? tr("overrun")
                            : tr("target %1 of %2 (%3 µm) %4")
                                  .arg(p.target + 1)
                                  .arg(p.targets)
                                  .arg(procedure_->cycle()[std::min(p.reached, p.stops - 1)].positionUm, 0, 'f', 1)
                                  .arg(p.direction > 0 ? QStringLiteral("↑") : QStringLiteral("↓"));
  const QString text = tr("%1 — %2, cycle %3 of %4").arg(stop, where).arg(p.repeat + 1).arg(p.repeats);
  if (running_) return text;
  return p.reached >= p.stops ? tr("done: %1 stops").arg(p.stops) : tr("ended at %1").arg(text);
}

QString Iso2302Dialog::resultText() const {
  if (!outcome_) return QString();
  const Iso2302Outcome& o = *outcome_;
  if (!o.ok) return tr("No result: %1.").arg(QString::fromStdString(o.error));
  const Iso2302Result& r = o.visionResult;
  auto q = [](const char* sym, const Iso2302Quantity& v) {
    return QStringLiteral("%1 = %2 ± %3 µm")
        .arg(QString::fromUtf8(sym))
        .arg(v.value, 0, 'f', 3)
        .arg(v.expandedUm, 0, 'f', 3);
  };
  return tr("Axis %1 (vision, U with k = 2): %2; %3; %4; %5; %6.\nRun file: %7")
      .arg(QString::fromUtf8(Iso2302Procedure::axisName(procedure_->plan().axis)), q("A", r.a), q("E", r.e),
           q("M", r.m), q("R", r.r), q("B", r.b), runFile_);
}

void Iso2302Dialog::showProgress() {
  const Iso2302Progress p = progress();
  bar_->setRange(0, static_cast<int>(std::max<std::size_t>(p.stops, 1)));
  bar_->setValue(static_cast<int>(p.reached));
  progressLabel_->setText(progressText());
}

void Iso2302Dialog::updateButtons() {
  const bool latched = !controller_ || controller_->eStopLatched();
  start_->setEnabled(!running_ && !latched);
  start_->setToolTip(latched ? tr("the e-stop is latched: reset it first") : QString());
  stop_->setEnabled(running_);
  export_->setEnabled(!running_ && !runFile_.isEmpty());
  open_->setEnabled(!running_ && !runFile_.isEmpty());
  for (QWidget* w :
       std::initializer_list<QWidget*>{axis_, targets_, repeats_, speed_, overrun_, dwell_, scaleU_, deviceU_})
    w->setEnabled(!running_);
}

Status Iso2302Dialog::exportReport(const QString& path) const {
  if (runFile_.isEmpty() || running_)
    return Status::fail(WorkbenchErrc::NoSession, "no finished test: nothing to report");
  QString format = QFileInfo(path).suffix().toLower();
  if (format == QLatin1String("htm")) format = QStringLiteral("html");
  if (format != QLatin1String("pdf") && format != QLatin1String("html"))
    return Status::fail(WorkbenchErrc::ReportFormat,
                        "the report file must end in .pdf or .html, got '" + path.toStdString() + "'");
  return ReportRenderer::exportRun(runFile_, format, path);
}

}  // namespace mtp
