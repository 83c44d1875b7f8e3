#include "SignalStop.h"

#include <pthread.h>

#include <cstdio>
#include <ctime>

namespace mtp::cli {

SignalStop::SignalStop() {
  sigemptyset(&set_);
  for (int s : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&set_, s);
  }
  pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  thread_ = std::thread([this] { wait(); });
}

SignalStop::~SignalStop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

std::string SignalStop::name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

void SignalStop::wait() {
  while (!quit_.load()) {
    const timespec poll{0, 100'000'000};  // look at quit_ ten times a second
    const int s = sigtimedwait(&set_, nullptr, &poll);
    if (s <= 0) continue;
    int none = 0;
    if (first_.compare_exchange_strong(none, s, std::memory_order_acq_rel)) {
      std::fprintf(stderr, "mtp: %s: stopping the run (send it again to abort at once)\n", name(s).c_str());
      continue;
    }
    // Second signal: the default action (termination), here and now.
    std::fprintf(stderr, "mtp: %s again: aborting\n", name(s).c_str());
    std::signal(s, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, s);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    std::raise(s);
  }
}

}  // namespace mtp::cli
