#pragma once
// The LCD on the simulated stage, as a TargetSink: it remembers every target shown with the time it
// became visible (a ring), and the layout it is drawn with, so that the simulated camera renders
// what was on the LCD at its exposure time. show() returns state.shownNs (the caller's time: a
// simulated LCD shows at once).
// Threads: show()/setLayout() from the host role; stateAt()/layout() from a vision thread (mutex).

#include <mutex>
#include <optional>

#include "mtp/base/TimedRing.h"
#include "mtp/hw/TargetSink.h"
#include "mtp/target/TargetLayout.h"

namespace mtp {

/// The simulated stage's LCD.
class SimulatedLcd final : public TargetSink {
 public:
  explicit SimulatedLcd(const TargetLayout& layout) : layout_(layout) {}
  std::int64_t show(const TargetState& state) override;
  /// Changes the layout the LCD draws (e.g. the polarity of the target).
  void setLayout(const TargetLayout& layout);
  /// The target visible at tNs (nullopt before the first show()).
  std::optional<TargetState> stateAt(std::int64_t tNs) const;
  TargetLayout layout() const;

 private:
  mutable std::mutex mutex_;
  TargetLayout layout_;
  TimedRing<TargetState, 1024> shown_;
};

}  // namespace mtp
