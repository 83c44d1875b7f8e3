#pragma once
// SIGINT / SIGTERM as a stop request for a long-running command (`mtp simulate`). While an
// instance lives, both signals are blocked in every thread and taken by its own thread
// (sigtimedwait), so no code runs in a signal handler: the first one sets signal() — the command
// stops its run, closes its file as stopped and prints its summary — and a second one ends the
// process at once with that signal's default action. A signal the process was started with
// ignored (SIG_IGN, e.g. SIGINT of a background job) stays ignored.
// Construct it before any other thread starts (threads inherit the blocked mask).

#include <atomic>
#include <csignal>
#include <string>
#include <thread>

namespace mtp::cli {

/// Turns SIGINT / SIGTERM into a polled stop request for the lifetime of the object.
class SignalStop {
 public:
  SignalStop();
  ~SignalStop();  ///< Restores the signal mask.
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;

  /// The first signal received (SIGINT or SIGTERM), 0 while none. Any thread, lock-free.
  int signal() const { return first_.load(std::memory_order_acquire); }
  /// "SIGINT", "SIGTERM", or "signal N".
  static std::string name(int signal);

 private:
  void wait();
  sigset_t set_{};
  sigset_t previous_{};
  std::atomic<int> first_{0};
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace mtp::cli
