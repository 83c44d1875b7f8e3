#include "mtp/widgets/MainWindow.h"

#include <qcustomplot.h>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QGuiApplication>
#include <QInputDialog>
#include <QKeySequence>
#include <QMenuBar>
#include <QMessageBox>
#include <QPointer>
#include <QScreen>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <chrono>
#include <cmath>

#include "mtp/GitHash.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/ProfileCalibration.h"
#include "mtp/io/ProfileFile.h"
#include "mtp/io/ProfileHardware.h"
#include "mtp/runtime/LiveFrame.h"
#include "mtp/target/TargetRasterizer.h"
#include "mtp/widgets/CalibrationWizard.h"
#include "mtp/widgets/CameraDialog.h"
#include "mtp/widgets/CameraPanel.h"
#include "mtp/widgets/EStopShortcut.h"
#include "mtp/widgets/GainCheck.h"
#include "mtp/widgets/ImageView.h"
#include "mtp/widgets/Iso2302Dialog.h"
#include "mtp/widgets/JogDriver.h"
#include "mtp/widgets/JogPanel.h"
#include "mtp/widgets/ParametersPanel.h"
#include "mtp/widgets/PathPlot.h"
#include "mtp/widgets/PositionReadout.h"
#include "mtp/widgets/RecordedRun.h"
#include "mtp/widgets/ReportRenderer.h"
#include "mtp/widgets/RunController.h"
#include "mtp/widgets/RunFileLoader.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"
#include "mtp/widgets/ScreenChooser.h"
#include "mtp/widgets/StageConnection.h"
#include "mtp/widgets/StageDialog.h"
#include "mtp/widgets/TargetWindow.h"
#include "mtp/widgets/TargetWindowSink.h"
#include "mtp/widgets/TimePlot.h"
#include "mtp/widgets/WorkbenchErrc.h"

namespace mtp {

namespace {

/// Plot decimation: one plotted sample per 10 ms of loop time (100 Hz of the 1 kHz ticks).
constexpr std::int64_t kPlotStepNs = 10'000'000;
/// Menu keys, spelled out (the QKeySequence::StandardKey ones are empty on some platforms: X11
/// without a desktop, offscreen), so that Help → Keyboard shortcuts says what works everywhere.
const QKeySequence kOpenKey(Qt::CTRL | Qt::Key_O);
const QKeySequence kSaveKey(Qt::CTRL | Qt::Key_S);
const QKeySequence kSaveAsKey(Qt::CTRL | Qt::SHIFT | Qt::Key_S);
const QKeySequence kQuitKey(Qt::CTRL | Qt::Key_Q);
/// Target preview zoom (screen px per LCD px) around the target.
constexpr double kPreviewZoom = 4.0;

/// The runtime's start target (LoopCore: the cross-hairs near the LCD centre, under the principal
/// point at the start). TickSample positions are relative to it.
TargetPlacement startTarget(const LcdGeometry& lcd) {
  TargetPlacement p;
  p.stripeIndex = 3 * (lcd.columns / 2) + 1;
  p.rowIndex = lcd.rows / 2;
  return p;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("MTP Workbench"));
  setObjectName("MainWindow");
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);

  controller_ = new RunController(defaultProfile().setup, this);
  stage_ = new StageConnection(this);
  profileName_ = tr("built-in default");

  // Centre: the four live plots.
  auto* centre = new QWidget(this);
  auto* grid = new QGridLayout(centre);
  grid->setContentsMargins(2, 2, 2, 2);
  pathPlot_ = new PathPlot(centre);
  pathPlot_->setObjectName("pathPlot");
  velocityPlot_ = new TimePlot(tr("Velocity"), tr("v [µm/s]"), centre);
  velocityPlot_->setObjectName("velocityPlot");
  velocityPlot_->addSeries(tr("v_x actual"), QColor(20, 90, 220));
  velocityPlot_->addSeries(tr("v_y actual"), QColor(200, 40, 40));
  velocityPlot_->addSeries(tr("v_x desired"), QColor(20, 90, 220), true);
  velocityPlot_->addSeries(tr("v_y desired"), QColor(200, 40, 40), true);
  predictorPlot_ = new TimePlot(tr("Predictor error"), tr("d̄, ē [µm]"), centre);
  predictorPlot_->setObjectName("predictorPlot");
  const int dX = predictorPlot_->addSeries(tr("d̄_x correction"), QColor(20, 90, 220));
  const int dY = predictorPlot_->addSeries(tr("d̄_y correction"), QColor(200, 40, 40));
  const int eX = predictorPlot_->addSeries(tr("ē_x true (simulation)"), QColor(20, 90, 220));
  const int eY = predictorPlot_->addSeries(tr("ē_y true (simulation)"), QColor(200, 40, 40));
  // One quantity at a time, x and y: ē = s − ŝ against the simulation's truth (eq. 6.16–6.18), or the
  // predictor's correction d̄ (eq. 6.17), the only one a hardware run has.
  trueErrorView_ = predictorPlot_->addView(tr("ē"), tr("ē = s − ŝ (eq. 6.16) [µm]"), {eX, eY});
  correctionView_ = predictorPlot_->addView(tr("d̄"), tr("d̄ correction (eq. 6.17) [µm]"), {dX, dY});
  voltagePlot_ = new TimePlot(tr("Control voltage"), tr("u [V]"), centre);
  voltagePlot_->setObjectName("voltagePlot");
  voltagePlot_->addSeries(tr("u_x"), QColor(20, 90, 220));
  voltagePlot_->addSeries(tr("u_y"), QColor(200, 40, 40));
  voltagePlot_->addSeries(tr("u_θ"), QColor(30, 150, 30));
  for (LivePlot* p : std::initializer_list<LivePlot*>{pathPlot_, velocityPlot_, predictorPlot_, voltagePlot_})
    p->setWindowS(kPlotWindowS);
  // Repaint counter: paint events of the velocity plot's widget, i.e. what reached the screen (a
  // replot that Qt coalesced away is not counted).
  velocityPlot_->plot()->installEventFilter(this);
  grid->addWidget(pathPlot_, 0, 0);
  grid->addWidget(velocityPlot_, 0, 1);
  grid->addWidget(predictorPlot_, 1, 0);
  grid->addWidget(voltagePlot_, 1, 1);
  setCentralWidget(centre);

  targetWindow_ = new TargetWindow(nullptr);
  // Targets reach the window through the runtime's TargetSink (queued on the control thread,
  // painted here), at the moment the host shows them — not mirrored from the drained ticks.
  targetSink_ = new TargetWindowSink(this);
  controller_->setTargetSink(targetSink_);
  connect(targetSink_, &TargetWindowSink::targetImageReady, this, &MainWindow::onTargetShown);
  connect(targetSink_, &TargetWindowSink::targetError, this,
          [this](const QString& m) { statusBar()->showMessage(tr("target: %1").arg(m), 5000); });
  buildDocks();
  buildMenus();
  runLoader_ = new RunFileLoader(this);
  connect(runLoader_, &RunFileLoader::loaded, this, &MainWindow::showRecordedRun);
  connect(runLoader_, &RunFileLoader::failed, this, [this](const QString& file, const QString& why) {
    statusBar()->showMessage(tr("run %1 not opened: %2").arg(file, why), 10000);
    auto* box = new QMessageBox(QMessageBox::Warning, tr("Open run"), tr("%1 not opened:\n%2").arg(file, why),
                                QMessageBox::Ok, this);
    box->setObjectName("openRunFailedBox");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  });

  status_ = new RunStatusWidget(this);
  status_->setObjectName("runStatus");
  statusBar()->addPermanentWidget(status_, 0);  // no stretch: temporary messages keep the left part

  // E-stop: the application's one latch (EStopState), F1 in every window (EStopShortcut); Esc keeps
  // its usual job (closes popups, cancels dialogs and wizards) and never latches.

  connect(controller_, &RunController::ticksDrained, this, &MainWindow::onTicks);
  connect(controller_, &RunController::framesDrained, this, &MainWindow::onFrames);
  connect(controller_, &RunController::progressChanged, this, &MainWindow::onProgress);
  connect(controller_, &RunController::runEnded, this, &MainWindow::onRunEnded);
  connect(controller_, &RunController::liveFrame, this, &MainWindow::onLiveFrame);
  // Replot after every drain (kDrainHz, precise timer): each replot has the samples just drained,
  // instead of a second timer beating against the drain.
  connect(controller_, &RunController::drained, this, &MainWindow::refreshPlots);
  connect(controller_, &RunController::message, this, [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(controller_, &RunController::eStopChanged, this, &MainWindow::showEStop);
  showEStop(controller_->eStopLatched());
  // A hardware camera opens off the GUI thread (RunController): show the wait, then the outcome.
  connect(controller_, &RunController::connectingChanged, this, [this](bool connecting, const QString& source) {
    runPanel_->setConnecting(connecting ? source : QString());
    cameraConnecting_ = connecting;
    if (!connecting && !controller_->active()) updateJogEnabled();  // cancelled / failed: nothing runs
    updateModeBadge();
  });
  connect(controller_, &RunController::cameraConnected, this, [this](const QString&) {
    runOnHardware_ = true;
    updateModeBadge();
  });
  connect(controller_, &RunController::cameraFailed, this, &MainWindow::onCameraFailed);
  // The StageLink stage (Hardware → Stage…, or the profile's hardware.stage) connects off the GUI
  // thread; from then on runs, hold runs (jog) and calibration wizards go through it.
  connect(stage_, &StageConnection::connected, this, [this](const QString& description) {
    controller_->setStage(stage_->driver());
    storeStageChoice(stage_->spec());
    statusBar()->showMessage(tr("stage: %1 — runs, jog and calibrations use it").arg(description), 8000);
    updateModeBadge();
  });
  connect(stage_, &StageConnection::failed, this, [this](const QString& spec, const QString& reason) {
    controller_->setStage(nullptr);
    statusBar()->showMessage(tr("stage %1 not connected: %2 — the simulated stage is used").arg(spec, reason), 15000);
    updateModeBadge();
  });
  connect(stage_, &StageConnection::disconnected, this, [this] {
    // A run on the stage ends (drive to zero) before the stage goes.
    if (controller_->stage() && controller_->hasSession()) controller_->stop();
    controller_->setStage(nullptr);
    updateModeBadge();
  });
  connect(stage_, &StageConnection::stateChanged, this, [this] { updateModeBadge(); });
  connect(targetWindow_, &TargetWindow::screenLost, this, [this](const QString& lost, QScreen* fallback) {
    const QString m =
        fallback ? tr("target screen '%1' disappeared — target window moved to '%2'").arg(lost, fallback->name())
                 : tr("target screen '%1' disappeared — no screen left for the target").arg(lost);
    statusBar()->showMessage(m, 15000);
    QMessageBox::warning(this, tr("Target screen"), m);
  });

  applySetup();
  QSettings settings;
  settingsRestored_ = restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
  restoreState(settings.value("mainWindow/state").toByteArray());
  fitToScreen();
}

void MainWindow::fitToScreen() {
  // 1560 × 960 where there is room, never larger than the screen's available area (a restored
  // geometry from a larger screen included): the docks and plots fit 1280 × 800.
  const QScreen* screen = this->screen() ? this->screen() : QGuiApplication::primaryScreen();
  QSize size = settingsRestored_ ? this->size() : QSize(1560, 960);
  if (screen) {
    const QRect avail = screen->availableGeometry();
    size = size.boundedTo(avail.size() - QSize(0, 30));  // the title bar of a window manager
    if (!avail.contains(geometry())) move(avail.topLeft());
  }
  resize(size.expandedTo(minimumSizeHint()));
}

MainWindow::~MainWindow() {
  // The session (and its threads, which call the target sink) ends before the sink and the window go.
  delete controller_;
  controller_ = nullptr;
  delete targetWindow_;
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::Paint && controller_ && watched == velocityPlot_->plot()) {
    ++replotCount_;
    if (controller_->active()) ++activeReplots_;
  }
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::buildDocks() {
  auto dock = [this](const QString& title, const char* name, QWidget* w, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(area, d);
    return d;
  };
  runPanel_ = new RunPanel(this);
  parameters_ = new ParametersPanel(this);
  jog_ = new JogPanel(this);
  camera_ = new CameraPanel(this);
  readout_ = new PositionReadout(this);
  auto* targetBox = new QWidget(this);
  auto* targetLayout = new QVBoxLayout(targetBox);
  targetLayout->setContentsMargins(2, 2, 2, 2);
  screens_ = new ScreenChooser(targetBox);
  targetPreview_ = new ImageView(targetBox);
  targetPreview_->setObjectName("targetPreview");
  targetLayout->addWidget(screens_);
  targetLayout->addWidget(targetPreview_, 1);

  auto* runDock = dock(tr("Run"), "runDock", runPanel_, Qt::LeftDockWidgetArea);
  // The readout stays in view under the run / parameters / jog tabs (added before the tabs: a
  // dock split off a tabbed one joins its tabs).
  dock(tr("Position"), "positionDock", readout_, Qt::LeftDockWidgetArea);
  auto* paramDock = dock(tr("Parameters"), "parametersDock", parameters_, Qt::LeftDockWidgetArea);
  auto* jogDock = dock(tr("Jog"), "jogDock", jog_, Qt::LeftDockWidgetArea);
  tabifyDockWidget(runDock, paramDock);
  tabifyDockWidget(paramDock, jogDock);
  runDock->raise();
  auto* camDock = dock(tr("Camera"), "cameraDock", camera_, Qt::RightDockWidgetArea);
  auto* targetDock = dock(tr("Target"), "targetDock", targetBox, Qt::RightDockWidgetArea);
  splitDockWidget(camDock, targetDock, Qt::Vertical);

  connect(runPanel_, &RunPanel::startRequested, this, [this] {
    QString error;
    if (!startRun(&error)) QMessageBox::warning(this, tr("Start"), error);
  });
  connect(runPanel_, &RunPanel::pauseRequested, controller_, &RunController::pause);
  connect(runPanel_, &RunPanel::resumeRequested, controller_, &RunController::resume);
  connect(runPanel_, &RunPanel::stopRequested, controller_, &RunController::stop);
  connect(runPanel_, &RunPanel::eStopRequested, controller_, &RunController::eStop);
  connect(runPanel_, &RunPanel::resetEStopRequested, controller_, &RunController::resetEStop);
  connect(runPanel_, &RunPanel::loadProfileRequested, this, &MainWindow::chooseProfile);
  connect(runPanel_, &RunPanel::pathChanged, this, [this](const PathPlan& plan) {
    std::vector<QPointF> pts;
    pts.reserve(plan.points.size());
    for (const PathPoint& p : plan.points) pts.emplace_back(p.xUm, p.yUm);
    pathPlot_->setDesiredPath(pts);
  });
  // The run panel built its default path before the connection: push it once.
  emit runPanel_->pathChanged(runPanel_->path());

  connect(parameters_, &ParametersPanel::applyRequested, this, &MainWindow::applyGains);
  // Jog: ramped moves streamed by the driver; from idle it starts a hold run (with fresh plots).
  jogDriver_ = new JogDriver(controller_, this);
  jogDriver_->setHoldStarter([this] { return startHoldRun(); });
  (void)jogDriver_->setSpeeds(jog_->speedUmS(), jog_->thetaSpeedMradS());
  auto jogResult = [this](const Status& s) {
    if (s) return;
    const QString m = QString::fromStdString(s.error().message);
    jog_->setStatus(m);
    statusBar()->showMessage(m, 8000);
  };
  connect(jog_, &JogPanel::holdPressed, this,
          [this, jogResult](Axis axis, int sign) { jogResult(jogDriver_->hold(axis, sign)); });
  connect(jog_, &JogPanel::holdReleased, jogDriver_, &JogDriver::release);
  connect(jog_, &JogPanel::stepRequested, this,
          [this, jogResult](Axis axis, double delta) { jogResult(jogDriver_->step(axis, delta)); });
  connect(jog_, &JogPanel::goToRequested, this,
          [this, jogResult](const Pose2& target) { jogResult(jogDriver_->goTo(target)); });
  connect(jog_, &JogPanel::stopRequested, jogDriver_, &JogDriver::stopAll);
  connect(jog_, &JogPanel::speedsChanged, this,
          [this, jogResult](double umS, double mradS) { jogResult(jogDriver_->setSpeeds(umS, mradS)); });
  connect(jogDriver_, &JogDriver::message, this, [this](const QString& m) {
    jog_->setStatus(m);
    statusBar()->showMessage(m, 6000);
  });
  connect(screens_, &ScreenChooser::showTargetRequested, targetWindow_, &TargetWindow::showOn);
  connect(screens_, &ScreenChooser::hideTargetRequested, targetWindow_, &QWidget::hide);
}

bool MainWindow::applyGains(const ControllerParams& p) {
  // The margins of the loop with the profile's model Ĝ, before → after, shown before anything is
  // applied; a change that destabilises a loop or more than doubles a gain is confirmed first.
  RunConfig run = controller_->active() ? controller_->runConfig() : runPanel_->config(controller_->profileConfig());
  if (!controller_->active()) run.predictor = parameters_->predictor();
  const GainCheck check = GainCheck::evaluate(controller_->controller(), p, run);
  if (check.needsConfirmation()) {
    const bool yes = confirmGains_ ? confirmGains_(check) : [&] {
      QMessageBox box(
          QMessageBox::Warning, tr("Apply controller gains"),
          check.unstable() ? tr("The new gains make a loop UNSTABLE.") : tr("The new gains more than double a gain."),
          QMessageBox::Apply | QMessageBox::Cancel, this);
      box.setObjectName("gainConfirmBox");
      box.setInformativeText(
          tr("%1\n\nApply anyway%2?")
              .arg(check.text(), controller_->active() ? tr(" (reaches the loop at the next tick)") : QString()));
      box.setDefaultButton(QMessageBox::Cancel);
      return box.exec() == QMessageBox::Apply;
    }();
    if (!yes) {
      parameters_->setStatus(tr("not applied.\n%1").arg(check.text()));
      return false;
    }
  }
  if (Status s = controller_->setController(p); !s) {
    parameters_->setStatus(tr("not applied: %1").arg(QString::fromStdString(s.error().message)));
    return false;
  }
  parameters_->setStatus((controller_->hasSession() ? tr("sent to the loop (applied at the next tick)")
                                                    : tr("stored; used by the next run")) +
                         QLatin1Char('\n') + check.text());
  return true;
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Load &profile…"), this, &MainWindow::chooseProfile);
  auto saveAs = [this] {
    const QString file = QFileDialog::getSaveFileName(
        this, tr("Save profile as"), profilePath_.isEmpty() ? QDir::home().filePath("profile.json") : profilePath_,
        tr("Profiles (*.json)"));
    if (file.isEmpty()) return;
    if (const Status st = saveProfileAs(file); !st)
      QMessageBox::warning(this, tr("Save profile"), QString::fromStdString(st.error().message));
  };
  file->addAction(tr("&Save profile"), kSaveKey, this, [this, saveAs] {
    if (profilePath_.isEmpty()) {
      saveAs();  // the built-in profile has no file
      return;
    }
    if (const Status st = saveProfileAs(profilePath_); !st)
      QMessageBox::warning(this, tr("Save profile"), QString::fromStdString(st.error().message));
  });
  file->addAction(tr("Save profile &as…"), kSaveAsKey, this, saveAs);
  file->addAction(tr("&Open run…"), kOpenKey, this, [this] {
    const QString run = QFileDialog::getOpenFileName(
        this, tr("Open run"),
        controller_->lastRunFile().isEmpty() ? controller_->runDirectory() : controller_->lastRunFile(),
        tr("MTP runs (*.mtprun)"));
    if (!run.isEmpty()) openRun(run);
  });
  file->addAction(tr("Export p&lots…"), this, &MainWindow::exportAllPlots);
  file->addAction(tr("Export &report…"), this, [this] {
    // A report of a recorded run (the last one by default): PDF, HTML or CSV by the file's suffix.
    const QString run = QFileDialog::getOpenFileName(
        this, tr("Run file"),
        controller_->lastRunFile().isEmpty() ? controller_->runDirectory() : controller_->lastRunFile(),
        tr("MTP runs (*.mtprun)"));
    if (run.isEmpty()) return;
    const QString out =
        QFileDialog::getSaveFileName(this, tr("Export report"), QFileInfo(run).completeBaseName() + ".pdf",
                                     tr("PDF (*.pdf);;HTML (*.html);;CSV time series (*.csv)"));
    if (out.isEmpty()) return;
    const QString format = QFileInfo(out).suffix().toLower();
    const Status st = ReportRenderer::exportRun(run, format.isEmpty() ? QStringLiteral("pdf") : format, out);
    if (!st.ok())
      QMessageBox::warning(this, tr("Export report"), QString::fromStdString(st.error().message));
    else
      statusBar()->showMessage(tr("report written: %1").arg(out), 8000);
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), kQuitKey, this, &QWidget::close);
  QMenu* run = menuBar()->addMenu(tr("&Run"));
  run->addAction(tr("&Start"), this, [this] {
    QString error;
    if (!startRun(&error)) QMessageBox::warning(this, tr("Start"), error);
  });
  run->addAction(tr("&Pause"), controller_, &RunController::pause);
  run->addAction(tr("&Resume"), controller_, &RunController::resume);
  run->addAction(tr("S&top"), controller_, &RunController::stop);
  // The key is EStopShortcut's (application-wide, modal dialogs included); the menu shows it.
  run->addAction(tr("&E-stop") + QLatin1Char('\t') + EStopShortcut::keyText(), controller_, &RunController::eStop);
  run->addAction(tr("Reset e-stop"), controller_, &RunController::resetEStop);
  QMenu* hardware = menuBar()->addMenu(tr("Hard&ware"));  // Alt+H is Help
  hardware->addAction(tr("&Camera…"), this, [this] { openCameraDialog(); });
  hardware->addAction(tr("&Stage…"), this, [this] { openStageDialog(); });
  QMenu* calib = menuBar()->addMenu(tr("&Calibration"));
  const std::pair<const char*, QString> kinds[] = {{"camera_target", tr("&Camera && target…")},
                                                   {"magnification", tr("&Magnification…")},
                                                   {"friction", tr("&Friction threshold…")},
                                                   {"sysid", tr("&System identification…")},
                                                   {"coaxial", tr("&Principal point / coaxial check…")}};
  for (const auto& [kind, label] : kinds) {
    calib->addAction(label, this, [this, k = std::string(kind)] { openCalibration(k); });
  }
  calib->addSeparator();
  calib->addAction(tr("&ISO 230-2 positioning test…"), this, [this] { openIso2302Test(); });
  calib->addAction(tr("&Restore previous calibration…"), this, [this] {
    QStringList items;
    for (const auto& [kind, id] : setup().calibrations.active)
      items << QStringLiteral("%1: %2").arg(QString::fromStdString(kind), QString::fromStdString(id));
    if (items.isEmpty()) {
      QMessageBox::information(this, tr("Restore calibration"),
                               tr("The profile in use (%1) has no active calibration.").arg(profileName_));
      return;
    }
    bool ok = false;
    const QString item = QInputDialog::getItem(
        this, tr("Restore calibration"),
        tr("Undo the active calibration of (its previous values and the calibration it replaced come back):"), items, 0,
        false, &ok);
    if (!ok) return;
    const auto r = restoreCalibration(item.section(QLatin1Char(':'), 0, 0).toStdString());
    if (!r)
      QMessageBox::warning(this, tr("Restore calibration"), QString::fromStdString(r.error().message));
    else
      statusBar()->showMessage(tr("calibration %1 withdrawn; profile %2 saved").arg(r.value(), profilePath_), 8000);
  });
  QMenu* view = menuBar()->addMenu(tr("&View"));
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
  view->addSeparator();
  view->addAction(tr("Identify screens"), this, [this] { screens_->identify(); });
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Keyboard shortcuts"), this, [this] {
    QMessageBox box(QMessageBox::Information, tr("Keyboard shortcuts"), tr("Keys of MTP Workbench"), QMessageBox::Ok,
                    this);
    box.setObjectName("shortcutsBox");
    box.setInformativeText(keyboardShortcutsText());
    box.exec();
  });
  help->addAction(tr("&About MTP Workbench"), this, [this] { QMessageBox::about(this, tr("About"), aboutText()); });
}

QString MainWindow::keyboardShortcutsText() {
  const auto key = [](const QKeySequence& k) { return k.toString(QKeySequence::NativeText); };
  return tr("%1\temergency stop, in every window (wizards and dialogs included)\n"
            "Esc\tcloses a popup, cancels a dialog or wizard (never an e-stop)\n"
            "%2\topen a recorded run (.mtprun) in the plots\n"
            "%3\tsave the profile in use (gains included)\n"
            "%4\tsave the profile as…\n"
            "%5\tquit\n"
            "%6")
      .arg(EStopShortcut::keyText(), key(kOpenKey), key(kSaveKey), key(kSaveAsKey), key(kQuitKey), JogPanel::keyHelp());
}

QString MainWindow::aboutText() {
  return tr("<b>MTP Workbench</b> %1<br>git commit %2<br>Qt %3<br><br>Vision-based XYθ positioning: a camera watches "
            "a target on an LCD carried by the stage; the 1 kHz loop closes through the vision measurement with a "
            "Smith predictor.")
      .arg(QStringLiteral(MTP_VERSION), QStringLiteral(MTP_GIT_HASH), QString::fromLatin1(qVersion()));
}

void MainWindow::openRun(const QString& file) {
  statusBar()->showMessage(tr("reading %1 …").arg(file), 0);
  runLoader_->load(file);
}

void MainWindow::showRecordedRun(const RecordedRun& run) {
  for (LivePlot* p : std::initializer_list<LivePlot*>{pathPlot_, velocityPlot_, predictorPlot_, voltagePlot_}) {
    p->clear();
    p->setWindowS(std::max(kPlotWindowS, run.durationS + 1.0));  // the whole run
  }
  std::vector<QPointF> desired;
  desired.reserve(run.samples.size());
  for (const RecordedRun::Sample& s : run.samples) desired.emplace_back(s.desiredXUm, s.desiredYUm);
  pathPlot_->setDesiredPath(desired);
  const RecordedRun::Sample* prev = nullptr;
  bool haveTrueError = false;
  for (const RecordedRun::Sample& s : run.samples) {
    pathPlot_->appendActual(s.tS, s.xUm, s.yUm);
    if (prev && s.tS > prev->tS) {
      const double dt = s.tS - prev->tS;
      velocityPlot_->append(0, s.tS, (s.xUm - prev->xUm) / dt);
      velocityPlot_->append(1, s.tS, (s.yUm - prev->yUm) / dt);
      velocityPlot_->append(2, s.tS, (s.desiredXUm - prev->desiredXUm) / dt);
      velocityPlot_->append(3, s.tS, (s.desiredYUm - prev->desiredYUm) / dt);
    }
    predictorPlot_->append(0, s.tS, s.correctionXUm);
    predictorPlot_->append(1, s.tS, s.correctionYUm);
    if (std::isfinite(s.predictorErrorXUm) && std::isfinite(s.predictorErrorYUm)) {
      predictorPlot_->append(2, s.tS, s.predictorErrorXUm);
      predictorPlot_->append(3, s.tS, s.predictorErrorYUm);
      haveTrueError = true;
    }
    voltagePlot_->append(0, s.tS, s.voltageX);
    voltagePlot_->append(1, s.tS, s.voltageY);
    prev = &s;
  }
  if (!haveTrueError) predictorPlot_->setView(correctionView_);
  refreshPlots();
  reviewedRun_ = run.file;
  statusBar()->showMessage(
      tr("reviewing %1: path '%2', %3, %4 ticks, %5 s (%6); Start clears it")
          .arg(QFileInfo(run.file).fileName(), QString::fromStdString(run.pathName), QString::fromStdString(run.status))
          .arg(run.ticks)
          .arg(run.durationS, 0, 'f', 1)
          .arg(run.truth ? tr("simulation truth") : tr("encoders")),
      0);
}

const Setup& MainWindow::setup() const { return controller_->setup(); }

bool MainWindow::loadProfile(const QString& file, QString* error) {
  try {
    LoadedProfile loaded = mtp::loadProfile(std::filesystem::path(file.toStdString()));
    const HardwareConfig hw = loaded.setup.hardware;
    controller_->setSetup(loaded.setup);
    profileName_ = QFileInfo(file).fileName();
    profilePath_ = file;
    QSettings().setValue("profile/path", QFileInfo(file).absoluteFilePath());  // the profile in use, next start
    setCameraSource(QString::fromStdString(hw.camera), hw.cameraExposureS);
    applyStageChoice(QString::fromStdString(hw.stage));
    applySetup();
    return true;
  } catch (const ConfigError& e) {
    const std::string why = e.key().empty() ? e.detail() : e.key() + ": " + e.detail();
    if (error) *error = tr("profile %1 refused: %2").arg(file, QString::fromStdString(why));
    return false;
  }
}

bool MainWindow::restoreLastProfile(QString* error) {
  const QString file = QSettings().value("profile/path").toString();
  if (file.isEmpty()) return false;
  if (!QFileInfo::exists(file)) {
    if (error) *error = tr("the profile used last, %1, is gone: using the built-in default").arg(file);
    return false;
  }
  return loadProfile(file, error);
}

Status MainWindow::saveProfileAs(const QString& file) {
  // The profile in use with the gains of the parameters in force and the camera chosen (what the
  // next run uses).
  Setup s = setup();
  s.hardware.camera = cameraSource_.toStdString();
  const ControllerParams& p = controller_->controller();
  ControllerSection& c = s.controller;
  c.saturationV = p.saturationV;
  if (!c.predictorModel) c.encoderAidedModel = p.encoderAidedModel;
  const AxisGains* g[3] = {&p.x, &p.y, &p.theta};
  for (std::size_t a = 0; a < 3; ++a) {
    AxisGainsSection& d = c.axis[a];
    d.kp = g[a]->kp;
    d.tiS = g[a]->tiS;
    d.tdS = g[a]->tdS;
    d.derivativeFilterS = g[a]->derivFilterS;
    d.integralResetUm = g[a]->integralResetUm;
    d.leadS = g[a]->leadS;
    d.lagS = g[a]->lagS;
    d.velocityFeedforward = g[a]->velocityFeedforward;
  }
  try {
    saveProfile(std::filesystem::path(file.toStdString()), toJson(s));
  } catch (const ConfigError& e) {
    return Status::fail(WorkbenchErrc::ProfileSave, "profile " + file.toStdString() + " not saved: " + e.what());
  }
  QString error;
  if (!loadProfile(file, &error)) return Status::fail(WorkbenchErrc::ProfileSave, error.toStdString());
  statusBar()->showMessage(tr("profile saved: %1 (gains included)").arg(file), 8000);
  return Ok{};
}

CalibrationWizard* MainWindow::openCalibration(const std::string& kind) {
  if (controller_->active() || controller_->connecting()) {
    if (!controller_->holdRun()) {
      QMessageBox::information(this, tr("Calibration"), tr("Stop the run before calibrating."));
      return nullptr;
    }
    controller_->endHold();  // a hold run only keeps the position for jogging
  }
  if (stage_->state() == StageConnection::State::Connecting) {
    QMessageBox::information(this, tr("Calibration"), tr("The stage is still connecting."));
    return nullptr;
  }
  if (stageWizard_) {
    QMessageBox::information(this, tr("Calibration"), tr("A calibration already uses the stage: close it first."));
    return nullptr;
  }
  // On the StageLink stage when one is connected, else on the built-in simulation; on the profile
  // in use.
  CalibrationWizard* w = stage_->isConnected()
                             ? CalibrationWizard::onStage(kind, stage_->driver(), setup(), profilePath_, {}, this)
                             : CalibrationWizard::simulated(kind, setup(), {}, profilePath_, {}, this);
  if (stage_->isConnected()) stageWizard_ = w;
  w->setAttribute(Qt::WA_DeleteOnClose);
  connect(w, &CalibrationWizard::calibrationAccepted, this, [this, w](const QString& id) {
    // Accept saved the profile (into its file, or where the operator chose for the built-in one):
    // it is the profile in use from now on.
    QString error;
    if (!w->profilePath().isEmpty() && !loadProfile(w->profilePath(), &error))
      QMessageBox::warning(this, tr("Calibration"), error);
    statusBar()->showMessage(tr("calibration %1 accepted and saved to %2").arg(id, w->profilePath()), 8000);
  });
  w->show();
  return w;
}

Iso2302Dialog* MainWindow::openIso2302Test() {
  if (controller_->active() && !controller_->holdRun()) {
    QMessageBox::information(this, tr("ISO 230-2 test"), tr("Stop the run before the positioning test."));
    return nullptr;
  }
  auto* d = new Iso2302Dialog(
      controller_,
      [this] {
        RunConfig c = runPanel_->config(controller_->profileConfig());
        c.predictor = parameters_->predictor();
        return c;
      },
      this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &Iso2302Dialog::testStarting, this, [this](const RunConfig& c) {
    beginRunView(c);
    std::vector<QPointF> path;
    for (const PathPoint& p : c.path.points) path.push_back(QPointF(p.xUm, p.yUm));
    pathPlot_->setDesiredPath(path);
  });
  d->show();
  return d;
}

Result<QString> MainWindow::restoreCalibration(const std::string& kind) {
  if (profilePath_.isEmpty())
    return Error{WorkbenchErrc::NoProfileFile, "the built-in profile has no calibrations to restore"};
  nlohmann::json doc = toJson(setup());
  auto withdrawn = restorePreviousCalibration(doc, kind);
  if (!withdrawn) return withdrawn.error();
  try {
    saveProfile(std::filesystem::path(profilePath_.toStdString()), doc);
  } catch (const ConfigError& e) {
    return Error{WorkbenchErrc::ProfileSave, "profile " + profilePath_.toStdString() + " not saved: " + e.what()};
  }
  QString error;
  if (!loadProfile(profilePath_, &error)) return Error{WorkbenchErrc::ProfileLoad, error.toStdString()};
  return QString::fromStdString(withdrawn.value().id);
}

void MainWindow::applySetup() {
  runPanel_->setProfileName(profileName_);
  // The profile's run sections (applyProfile, as the CLI): path limits for the run panel's check,
  // controller gains for the parameters panel; the model Ĝ and the other limits ride along in
  // profileConfig(), the base of every run's config.
  runPanel_->setLimits(controller_->profileConfig().safety.path);
  parameters_->setParams(controller_->controller());
  QString cal;
  try {
    cal = QString::fromStdString(calibrationStatusText(setup().calibrations));
  } catch (const ConfigError& e) {
    cal = tr("calibrations unreadable: %1").arg(QString::fromUtf8(e.what()));
  }
  status_->setCalibration(cal);
  updateModeBadge();
  // Idle target: the cross-hairs at the LCD centre, so the window and preview show something real.
  const LcdGeometry& lcd = setup().lcd;
  displayLayout_ = setup().target;
  targetSink_->setDisplay(lcd, displayLayout_);
  shownTarget_.reset();
  const TargetPlacement idle = startTarget(lcd);
  showTarget(idle);
  startPlacement_ = idle;
  camera_->showMessage(tr("camera frames appear when a run with render vision starts (%1)")
                           .arg(cameraSource_.isEmpty() ? tr("synthetic camera") : cameraSource_));
}

void MainWindow::setCameraSource(const QString& source, double exposureS) {
  cameraSource_ = source.trimmed();
  cameraExposureS_ = exposureS;
  runOnHardware_ = false;
  updateModeBadge();
}

void MainWindow::updateModeBadge() {
  const bool camera = !cameraSource_.isEmpty();
  const QString use = cameraConnecting_ ? tr("connecting…") : runOnHardware_ ? tr("in use") : tr("opened at run start");
  status_->setCameraMode(camera, camera ? tr("camera: %1 (%2)").arg(cameraSource_, use)
                                        : tr("synthetic camera (rendering the simulated LCD)"));
  const StageConnection::State st = stage_->state();
  QString stage = tr("simulated XYθ stage");
  if (st == StageConnection::State::Connecting) stage = tr("StageLink stage %1: connecting…").arg(stage_->spec());
  if (st == StageConnection::State::Connected)
    stage = tr("%1; the synthetic camera renders where its encoders put the stage")
                .arg(QString::fromStdString(stage_->driver()->describe()));
  status_->setStageMode(st == StageConnection::State::Connected, stage);
}

StageDialog* MainWindow::openStageDialog() {
  auto* d = new StageDialog(stage_, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  // The operator's Disconnect: the simulated stage from now on, in the profile too.
  connect(d, &StageDialog::stageReleased, this, [this] { storeStageChoice(QString()); });
  if (stage_->spec().isEmpty() && !setup().hardware.stage.empty())
    d->setSpecText(QString::fromStdString(setup().hardware.stage));
  d->show();
  return d;
}

void MainWindow::applyStageChoice(const QString& spec) {
  if (spec == stage_->spec() && stage_->state() != StageConnection::State::Disconnected) return;
  if (spec.isEmpty()) {
    if (stage_->state() != StageConnection::State::Disconnected) stage_->disconnectFrom();
    return;
  }
  stage_->connectTo(spec);
}

void MainWindow::storeStageChoice(const QString& spec) {
  // The profile says which stage is used: the connected one from now on.
  Setup s = setup();
  if (s.hardware.stage == spec.toStdString()) return;
  s.hardware.stage = spec.toStdString();
  try {
    controller_->setSetup(s);
    if (!profilePath_.isEmpty()) saveProfile(std::filesystem::path(profilePath_.toStdString()), toJson(s));
  } catch (const ConfigError& e) {
    statusBar()->showMessage(tr("stage %1 not stored in the profile: %2").arg(spec, QString::fromUtf8(e.what())),
                             15000);
  }
}

CameraDialog* MainWindow::openCameraDialog() {
  auto* d = new CameraDialog(cameraSource_, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &CameraDialog::sourceChosen, this, [this](const QString& src) {
    setCameraSource(src, cameraExposureS_);
    statusBar()->showMessage(
        src.isEmpty() ? tr("camera: synthetic (simulation)") : tr("camera: %1 — used from the next run").arg(src),
        8000);
  });
  connect(d, &CameraDialog::testFinished, this, [this](bool ok, const QString& m) {
    if (!ok) statusBar()->showMessage(m, 10000);
  });
  d->show();
  return d;
}

void MainWindow::chooseProfile() {
  const QString file = QFileDialog::getOpenFileName(this, tr("Load profile"), QString(), tr("Profiles (*.json)"));
  if (file.isEmpty()) return;
  QString error;
  if (!loadProfile(file, &error)) QMessageBox::warning(this, tr("Profile"), error);
}

void MainWindow::beginRunView(const RunConfig& config) {
  reviewedRun_.clear();
  for (LivePlot* p : std::initializer_list<LivePlot*>{pathPlot_, velocityPlot_, predictorPlot_, voltagePlot_})
    p->setWindowS(kPlotWindowS);
  runConfig_ = config;
  fallbackConfig_ = config;
  // ē needs the simulation's truth through vision feedback: other runs show their correction d̄.
  if (config.feedback != FeedbackSource::Vision || stage_->state() == StageConnection::State::Connected)
    predictorPlot_->setView(correctionView_);
  displayLayout_ = setup().target;
  displayLayout_.offsetCode.enabled = config.protocol == CommandProtocol::DigitalCode;
  targetSink_->setDisplay(setup().lcd, displayLayout_);
  shownTarget_.reset();
  pathPlot_->clear();
  velocityPlot_->clear();
  predictorPlot_->clear();
  voltagePlot_->clear();
  haveRunStart_ = false;
  haveLastPlotted_ = false;
  firstTargetUm_.reset();
  readout_->clear();
  eSum2_ = 0;
  eCount_ = 0;
  activeReplots_ = 0;
  activeRefreshes_ = 0;
  activeWallS_ = 0;
}

Status MainWindow::stageBusy() const {
  if (stage_->state() == StageConnection::State::Connecting)
    return Status::fail(WorkbenchErrc::StageConnecting, "the StageLink stage is still connecting");
  if (stageWizard_)
    return Status::fail(WorkbenchErrc::StageHeld, "a calibration wizard uses the stage: close it first");
  return Ok{};
}

Status MainWindow::startHoldRun() {
  if (Status b = stageBusy(); !b) return b;
  // The run panel's loop settings (vision, feedback, protocol, pacing) with the hold path; the
  // simulated camera (a hardware camera would make the jog wait for it).
  RunConfig config = runPanel_->config(controller_->profileConfig());
  config.predictor = parameters_->predictor();
  config.path = RunController::holdPath();
  beginRunView(config);
  pathPlot_->setDesiredPath({QPointF(0, 0)});  // the hold run's path: its start
  const Status s = controller_->startHold(config);
  if (s) showVisionMessage();
  updateJogEnabled();
  return s;
}

void MainWindow::updateJogEnabled() {
  const bool moving =
      controller_->active() && !controller_->holdRun() && controller_->progress().state == RunState::Running;
  jog_->setEnabled(!controller_->eStopLatched() && !controller_->connecting() && !moving);
}

bool MainWindow::startRun(QString* error) {
  if (Status b = stageBusy(); !b) {
    if (error) *error = QString::fromStdString(b.error().message);
    statusBar()->showMessage(tr("start refused: %1").arg(QString::fromStdString(b.error().message)), 10000);
    return false;
  }
  controller_->endHold();  // Start replaces a hold run (its last ticks drained before the plots clear)
  RunConfig config = runPanel_->config(controller_->profileConfig());
  config.predictor = parameters_->predictor();
  beginRunView(config);
  emit runPanel_->pathChanged(runPanel_->path());  // the desired path again (after a hold run)
  Status s = Ok{};
  runOnHardware_ = false;
  if (!cameraSource_.isEmpty()) {
    // A hardware camera: the real estimator on its frames (render vision); the stage stays
    // simulated. Ok = connecting: the controller opens the camera off this thread; the run starts
    // when it answers (cameraConnected) or falls back to the simulation (onCameraFailed).
    RunConfig hw = config;
    hw.vision = VisionMode::Render;
    hw.cameraSource = cameraSource_.toStdString();
    hw.cameraExposureS = cameraExposureS_;
    s = controller_->start(hw);
    if (s) runConfig_ = hw;
  } else {
    s = controller_->start(config);
  }
  updateModeBadge();
  if (!s) {
    if (error) *error = QString::fromStdString(s.error().message);
    statusBar()->showMessage(tr("start refused: %1").arg(QString::fromStdString(s.error().message)), 10000);
    return false;
  }
  showVisionMessage();
  jog_->setEnabled(false);
  return true;
}

void MainWindow::onCameraFailed(const QString& source, const QString& reason) {
  // Missing hardware: say so, and run on the simulation.
  const QString m = tr("camera '%1' not available: %2 — running on the simulated camera").arg(source, reason);
  setCameraSource(QString());  // the badge says what runs: the simulation
  runConfig_ = fallbackConfig_;
  const Status s = controller_->start(fallbackConfig_);
  statusBar()->showMessage(s ? m : tr("%1; start refused: %2").arg(m, QString::fromStdString(s.error().message)),
                           15000);  // after the controller's "run started"
  auto* box = new QMessageBox(QMessageBox::Warning, tr("Camera"), m, QMessageBox::Ok, this);
  box->setObjectName("cameraMissingBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();  // non-modal: the run and the GUI go on
  if (s)
    showVisionMessage();
  else
    updateJogEnabled();
}

void MainWindow::showVisionMessage() {
  if (runConfig_.vision != VisionMode::Render)
    camera_->showMessage(tr("vision '%1': no camera frames (the loop measures %2)")
                             .arg(QString::fromStdString(toString(runConfig_.vision)),
                                  runConfig_.vision == VisionMode::Model ? tr("truth + estimator noise")
                                                                         : tr("the exact truth at 1 kHz")));
}

void MainWindow::onTicks(const std::vector<TickSample>& ticks) {
  if (ticks.empty()) return;
  if (!haveRunStart_) {
    runStartNs_ = ticks.front().tNs;
    haveRunStart_ = true;
  }
  if (!firstTargetUm_) {
    startPlacement_ = startTarget(setup().lcd);
    firstTargetUm_ = targetReferenceUm(setup().lcd, setup().target.pattern, startPlacement_);
  }
  const Eigen::Vector2d ref = targetReferenceUm(setup().lcd, setup().target.pattern, ticks.back().target);
  for (const TickSample& t : ticks) {
    if (haveLastPlotted_ && t.tNs - lastPlotted_.tNs < kPlotStepNs) continue;
    const double tS = double(t.tNs - runStartNs_) * 1e-9;
    pathPlot_->appendActual(tS, t.truth.x, t.truth.y);
    if (haveLastPlotted_) {
      const double dt = double(t.tNs - lastPlotted_.tNs) * 1e-9;
      velocityPlot_->append(0, tS, (t.truth.x - lastPlotted_.truth.x) / dt);
      velocityPlot_->append(1, tS, (t.truth.y - lastPlotted_.truth.y) / dt);
      velocityPlot_->append(2, tS, (t.desired.x - lastPlotted_.desired.x) / dt);
      velocityPlot_->append(3, tS, (t.desired.y - lastPlotted_.desired.y) / dt);
    }
    predictorPlot_->append(0, tS, t.correction.x);
    predictorPlot_->append(1, tS, t.correction.y);
    // ē = s − ŝ (eq. 6.16–6.18) as the loop computed it (the run statistics and the report use the
    // same); NaN where the run has no truth (encoder feedback, a hardware stage).
    if (std::isfinite(t.predictorErrorUm[0]) && std::isfinite(t.predictorErrorUm[1])) {
      const double ex = t.predictorErrorUm[0], ey = t.predictorErrorUm[1];
      predictorPlot_->append(2, tS, ex);
      predictorPlot_->append(3, tS, ey);
      eSum2_ += ex * ex + ey * ey;
      ++eCount_;
    }
    voltagePlot_->append(0, tS, t.voltage[0]);
    voltagePlot_->append(1, tS, t.voltage[1]);
    voltagePlot_->append(2, tS, t.voltage[2]);
    lastPlotted_ = t;
    haveLastPlotted_ = true;
  }
  const double tS = double(ticks.back().tNs - runStartNs_) * 1e-9;
  const Eigen::Vector2d rel = ref - *firstTargetUm_;
  pathPlot_->appendTarget(tS, rel.x(), rel.y());

  // Readout: encoders, and the following error against the position the loop uses (the vision
  // estimate ŝ turned into a stage position, or the encoders).
  const TickSample& last = ticks.back();
  lastEncoder_ = Pose2{last.encoder[0], last.encoder[1], last.encoder[2]};
  readout_->showEncoder(lastEncoder_);
  const Pose2 loopPos =
      runConfig_.feedback == FeedbackSource::Vision ? stagePositionOf(last.target, last.feedback) : lastEncoder_;
  readout_->showFollowingError(
      Pose2{last.desired.x - loopPos.x, last.desired.y - loopPos.y, last.desired.theta - last.feedback.theta});
}

Pose2 MainWindow::stagePositionOf(const TargetPlacement& target, const Pose2& relative) const {
  // α = 0: the runtime's H_m maps stage axes onto LCD axes unrotated, so LCD µm are stage µm.
  const Eigen::Vector2d ref0 = firstTargetUm_ ? *firstTargetUm_ : Eigen::Vector2d(0, 0);
  const Eigen::Vector2d t = targetReferenceUm(setup().lcd, setup().target.pattern, target) - ref0;
  return Pose2{t.x() - target.codeOffsetXUm - relative.x, t.y() - target.codeOffsetYUm - relative.y, relative.theta};
}

void MainWindow::onTargetShown(const TargetState& state, const QImage& image) { applyTarget(state.placement, image); }

void MainWindow::onLiveFrame(const std::shared_ptr<const LiveFrame>& frame) {
  if (!frame) return;
  camera_->showLiveFrame(*frame);
  // The estimator's own σ of this frame (LCD µm = stage µm: the command splitter maps the axes
  // unrotated); frames without an estimate (model vision, a failed frame) leave the running σ.
  const PoseEstimate& e = frame->estimate;
  if (frame->estimated && e.sigmaXUm > 0 && e.sigmaYUm > 0)
    readout_->setReportedSigma(Pose2{e.sigmaXUm, e.sigmaYUm, e.sigmaThetaRad});
  else
    readout_->setReportedSigma(std::nullopt);
}

void MainWindow::onFrames(const std::vector<FrameSample>& frames) {
  if (!firstTargetUm_) return;  // no tick yet: no start reference
  for (const FrameSample& f : frames)
    if (f.valid) readout_->addVision(stagePositionOf(f.target, f.measured), lastEncoder_);
}

long long MainWindow::monitorFrames() const { return camera_->framesShown(); }

void MainWindow::showTarget(const TargetPlacement& placement) {
  if (shownTarget_ && *shownTarget_ == placement) return;
  auto image = TargetWindowSink::rasterize(setup().lcd, displayLayout_, placement);
  if (!image) {
    statusBar()->showMessage(tr("target: %1").arg(QString::fromStdString(image.error().message)), 5000);
    return;
  }
  applyTarget(placement, *image);
}

void MainWindow::applyTarget(const TargetPlacement& placement, const QImage& image) {
  shownTarget_ = placement;
  targetWindow_->setTargetImage(image);
  targetPreview_->setImage(image);
  if (!targetPreview_->userMoved()) {
    const Eigen::Vector2d ref = targetReferenceUm(setup().lcd, displayLayout_.pattern, placement);
    targetPreview_->centerOn(QPointF(ref.x() / setup().lcd.pitchHUm - 0.5, ref.y() / setup().lcd.pitchVUm - 0.5),
                             kPreviewZoom);
  }
}

void MainWindow::onProgress(const RunProgress& p) {
  runPanel_->showProgress(p);
  status_->setHoldRun(controller_->holdRun());
  status_->showProgress(p);
  updateJogEnabled();
}

void MainWindow::showEStop(bool latched) {
  runPanel_->setEStopLatched(latched);
  status_->setEStopLatched(latched);
  setWindowTitle(latched ? tr("MTP Workbench — E-STOP LATCHED") : tr("MTP Workbench"));
  updateJogEnabled();
}

void MainWindow::onRunEnded(const RunSummary& s) {
  lastSummary_ = s;
  updateJogEnabled();
  const QString text = runSummaryText(s);
  statusBar()->showMessage(tr("run %1").arg(text), 0);
  runPanel_->setLastRun(text);
}

QString MainWindow::runSummaryText(const RunSummary& s) {
  QString faults;
  for (const Fault f : s.faults) faults += QString::fromStdString(toString(f)) + ' ';
  const QString settle =
      s.settleDevUm >= 0.005 ? tr(", settling past the end %1 µm").arg(s.settleDevUm, 0, 'f', 2) : QString();
  return tr("%1: max dev %2 µm, rms %3 µm, %4 s%5%6")
      .arg(QString::fromStdString(toString(s.finalState)))
      .arg(s.maxDevUm, 0, 'f', 2)
      .arg(s.rmsDevUm, 0, 'f', 2)
      .arg(s.completionS, 0, 'f', 1)
      .arg(settle, faults.isEmpty() ? QString() : tr(", faults: %1").arg(faults.trimmed()));
}

double MainWindow::runRepaintRateHz() const { return activeWallS_ > 0 ? activeReplots_ / activeWallS_ : 0.0; }
double MainWindow::runRefreshRateHz() const { return activeWallS_ > 0 ? activeRefreshes_ / activeWallS_ : 0.0; }

double MainWindow::plottedPredictorErrorRmsUm() const { return eCount_ ? std::sqrt(eSum2_ / double(eCount_)) : 0.0; }

void MainWindow::refreshPlots() {
  ++refreshCount_;
  const std::int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (controller_->active() && lastRefreshWallNs_ != 0) {
    activeWallS_ += double(now - lastRefreshWallNs_) * 1e-9;
    ++activeRefreshes_;
  }
  lastRefreshWallNs_ = now;
  pathPlot_->refresh();
  velocityPlot_->refresh();
  predictorPlot_->refresh();
  voltagePlot_->refresh();
}

void MainWindow::exportAllPlots() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export plots to"));
  if (dir.isEmpty()) return;
  QStringList failed;
  const std::pair<LivePlot*, const char*> plots[] = {
      {pathPlot_, "path"}, {velocityPlot_, "velocity"}, {predictorPlot_, "predictor_error"}, {voltagePlot_, "voltage"}};
  for (const auto& [plot, name] : plots) {
    for (const char* ext : {"png", "pdf", "csv"}) {
      const QString file = QStringLiteral("%1/%2.%3").arg(dir, QString::fromLatin1(name), QString::fromLatin1(ext));
      if (!plot->exportTo(file)) failed << file;
    }
  }
  if (!failed.isEmpty())
    QMessageBox::warning(this, tr("Export"), tr("could not write:\n%1").arg(failed.join('\n')));
  else
    statusBar()->showMessage(tr("plots exported to %1").arg(dir), 6000);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  controller_->stop();
  targetWindow_->close();
  QSettings settings;
  settings.setValue("mainWindow/geometry", saveGeometry());
  settings.setValue("mainWindow/state", saveState());
  event->accept();
}

}  // namespace mtp
