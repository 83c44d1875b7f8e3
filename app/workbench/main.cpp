// mtp-workbench: the GUI. Refuses politely when there is no display to open; --help and --version
// are answered before any display is needed (a QCoreApplication parses them).
//   mtp-workbench [--profile P] [--autorun PATH] [--exit-after S] [--screenshot FILE]
// --autorun starts a run on PATH (a built-in name or a CSV / G-code file) once the window is up;
// --exit-after quits with status 0 after S seconds (grabbing the window to --screenshot first).
#include <QApplication>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>
#include <QIcon>
#include <QPixmap>
#include <QStatusBar>
#include <QTimer>
#include <clocale>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <qcustomplot.h>
#include "mtp/GitHash.h"
#include "mtp/command/PathGenerators.h"
#include "mtp/command/PathLoader.h"
#include "mtp/widgets/MainWindow.h"
#include "mtp/widgets/PathPlot.h"
#include "mtp/widgets/RunPanel.h"
#include "mtp/widgets/RunStatusWidget.h"
#include "mtp/widgets/TimePlot.h"

namespace {
bool haveDisplay() {
  const char* qpa = std::getenv("QT_QPA_PLATFORM");
  if (qpa && *qpa) return true;
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

/// The options of mtp-workbench (help and version included) on `cli`.
struct Options {
  QCommandLineOption profile{"profile", "Profile JSON to load (default: the profile used last).", "P"};
  QCommandLineOption autorun{"autorun", "Start a run on PATH (built-in name or CSV/G-code file).", "PATH"};
  QCommandLineOption exitAfter{"exit-after", "Quit with status 0 after S seconds.", "S"};
  QCommandLineOption screenshot{"screenshot", "Grab the main window to FILE before quitting.", "FILE"};
  void addTo(QCommandLineParser& cli) const {
    cli.setApplicationDescription(
        "MTP Workbench: vision-based XYθ positioning through a dynamic LCD target.\n"
        "E-stop: F1 in every window. Without a display: xvfb-run -s \"-screen 0 1600x1000x24\" mtp-workbench");
    cli.addHelpOption();
    cli.addVersionOption();
    cli.addOptions({profile, autorun, exitAfter, screenshot});
  }
};

void describeApplication() {
  QCoreApplication::setOrganizationName("MTP");
  QCoreApplication::setApplicationName("mtp-workbench");
  QCoreApplication::setApplicationVersion(QStringLiteral(MTP_VERSION " (commit " MTP_GIT_HASH ")"));
}

bool wantsHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") return true;
  }
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  if (wantsHelpOrVersion(argc, argv)) {
    // No display needed: the core application parses, prints and exits (status 0).
    QCoreApplication core(argc, argv);
    describeApplication();
    QCommandLineParser cli;
    Options options;
    options.addTo(cli);
    cli.process(core);
    return 0;
  }
  if (!haveDisplay()) {
    std::cerr << "mtp-workbench: no display (DISPLAY and WAYLAND_DISPLAY are unset).\n"
                 "  Run it under a virtual display:  xvfb-run -s \"-screen 0 1600x1000x24\" mtp-workbench\n"
                 "  or headless from the command line:  mtp --help  (mtp simulate, mtp estimate, ...)\n";
    return 1;
  }
  QApplication app(argc, argv);
  std::setlocale(LC_NUMERIC, "C");
  describeApplication();
  QApplication::setApplicationName("MTP Workbench");  // settings folder and window titles as before
  QApplication::setWindowIcon(QIcon(":/icons/mtp-workbench.svg"));

  QCommandLineParser cli;
  const Options options;
  options.addTo(cli);
  cli.process(app);
  const QCommandLineOption& profile = options.profile;
  const QCommandLineOption& autorun = options.autorun;
  const QCommandLineOption& exitAfter = options.exitAfter;
  const QCommandLineOption& screenshot = options.screenshot;

  mtp::MainWindow window;
  if (cli.isSet(profile)) {
    QString error;
    if (!window.loadProfile(cli.value(profile), &error)) {
      std::cerr << "mtp-workbench: " << error.toStdString() << "\n";
      return 2;
    }
  } else {
    // The profile in use when the workbench last closed (QSettings), else the built-in default.
    QString error;
    if (!window.restoreLastProfile(&error) && !error.isEmpty())
      std::cerr << "mtp-workbench: " << error.toStdString() << "\n";
  }
  window.show();

  if (cli.isSet(autorun)) {
    const QString path = cli.value(autorun);
    if (!window.runPanel()->selectPath(path)) {
      // Say why: an unknown name, or the file's own error; and what the built-ins are.
      const std::string builtins = mtp::builtinPathList();  // the CLI's and the path chooser's list
      std::string why;
      if (!QFileInfo::exists(path)) {
        why = "not a built-in path and no such file";
      } else {
        auto plan = mtp::loadPathFile(std::filesystem::path(path.toStdString()));
        why = plan ? "path refused" : plan.error().message;
      }
      std::cerr << "mtp-workbench: --autorun " << path.toStdString() << ": " << why << " (built-in paths: " << builtins
                << ")\n";
      return 2;
    }
    QTimer::singleShot(300, &window, [&window] {
      QString error;
      if (!window.startRun(&error)) {
        std::cerr << "mtp-workbench: run refused: " << error.toStdString() << "\n";
        QApplication::exit(1);
      }
    });
  }
  if (cli.isSet(exitAfter)) {
    bool ok = false;
    const double seconds = cli.value(exitAfter).toDouble(&ok);
    if (!ok || seconds < 0) {
      std::cerr << "mtp-workbench: --exit-after needs a number of seconds, got '" << cli.value(exitAfter).toStdString()
                << "'\n";
      return 2;
    }
    const QString shot = cli.value(screenshot);
    QTimer::singleShot(int(seconds * 1000), &window, [&window, shot] {
      std::cout << "status: " << window.statusWidget()->text().toStdString() << "\n";
      if (!window.statusBar()->currentMessage().isEmpty())
        std::cout << "message: " << window.statusBar()->currentMessage().toStdString() << "\n";
      if (window.lastSummary()) {
        const auto& s = *window.lastSummary();
        std::cout << "last run: completed " << (s.completed ? "yes" : "no") << ", max_dev_um " << s.maxDevUm
                  << ", rms_dev_um " << s.rmsDevUm << ", completion_s " << s.completionS << ", predictor_error_rms_um "
                  << s.predictorErrorRmsUm << " (plotted ē: " << window.plottedPredictorErrorRmsUm() << ")\n";
        std::cout << "gui: " << window.runRepaintRateHz() << " plot repaints/s during the run ("
                  << window.runRefreshRateHz() << " drains/s), " << window.monitorFrames() << " camera-view frames\n";
      }
      std::cout << "replot ms: path " << window.pathPlot()->plot()->replotTime(true) << " vel "
                << window.velocityPlot()->plot()->replotTime(true) << " pred "
                << window.predictorPlot()->plot()->replotTime(true) << " volt "
                << window.voltagePlot()->plot()->replotTime(true) << "\n";
      if (!shot.isEmpty()) {
        if (!window.grab().save(shot)) {
          std::cerr << "mtp-workbench: could not write screenshot " << shot.toStdString() << "\n";
          QApplication::exit(1);
          return;
        }
        std::cout << "screenshot: " << shot.toStdString() << "\n";
      }
      window.close();
      QApplication::exit(0);
    });
  } else if (cli.isSet(screenshot)) {
    std::cerr << "mtp-workbench: --screenshot needs --exit-after S\n";
    return 2;
  }
  return QApplication::exec();
}
