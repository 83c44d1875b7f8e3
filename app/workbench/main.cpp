// mtp-workbench: the GUI. Refuses politely when there is no display to open.
#include <QApplication>
#include <clocale>
#include <cstdlib>
#include <iostream>

#include "mtp/widgets/MainWindow.h"

namespace {
bool haveDisplay() {
  const char* qpa = std::getenv("QT_QPA_PLATFORM");
  if (qpa && *qpa) return true;
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}
}  // namespace

int main(int argc, char** argv) {
  if (!haveDisplay()) {
    std::cerr << "mtp-workbench: no display (DISPLAY and WAYLAND_DISPLAY are unset).\n"
                 "  Run it under a virtual display:  xvfb-run -s \"-screen 0 1600x1000x24\" mtp-workbench\n"
                 "  or headless from the command line:  mtp --help  (mtp simulate, mtp estimate, ...)\n";
    return 1;
  }
  QApplication app(argc, argv);
  std::setlocale(LC_NUMERIC, "C");
  QApplication::setOrganizationName("MTP");
  QApplication::setApplicationName("MTP Workbench");
  QApplication::setApplicationVersion(MTP_VERSION);
  mtp::MainWindow window;
  window.show();
  return QApplication::exec();
}
