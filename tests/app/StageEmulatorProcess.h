#pragma once
// A running `mtp stage-emulator ARGS` (a child process) and the first JSON line it printed (its
// device), for the tests that drive a StageLink stage: CLI runs and calibrations, the workbench.
// The destructor kills it (SIGKILL) unless terminate() ended it.
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "CliRun.h"

namespace cli_test {

struct StageEmulatorProcess {
  Background bg;
  nlohmann::json first;
  bool stopped = false;

  /// Starts it and waits up to 5 s for the first line.
  explicit StageEmulatorProcess(const std::string& args) {
    bg = startMtp("stage-emulator " + args);
    for (int i = 0; i < 500 && first.is_null(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::ifstream in(bg.outFile);
      std::string line;
      if (std::getline(in, line) && !line.empty() && in.good()) first = nlohmann::json::parse(line, nullptr, false);
    }
  }
  ~StageEmulatorProcess() {
    if (!stopped && bg.pid > 0) {
      kill(bg.pid, SIGKILL);
      (void)bg.wait();
    }
  }
  StageEmulatorProcess(const StageEmulatorProcess&) = delete;
  StageEmulatorProcess& operator=(const StageEmulatorProcess&) = delete;
  /// "serial:/dev/pts/N" or "udp:ADDR:PORT" ("" when it did not start).
  std::string stage() const { return first.is_object() ? first.value("stage", "") : ""; }
  /// Ends it with `sig`; its exit status and output (the last line: the device's counters).
  Output terminate(int sig = SIGTERM) {
    kill(bg.pid, sig);
    stopped = true;
    return bg.wait();
  }
};

}  // namespace cli_test
