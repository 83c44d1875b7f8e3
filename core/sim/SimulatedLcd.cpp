#include "mtp/sim/SimulatedLcd.h"

namespace mtp {

std::int64_t SimulatedLcd::show(const TargetState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A show stamped before the newest one (a clock that stepped back) replaces nothing: it is
  // recorded at the newest time so that the LCD always shows the last target it was given.
  if (!shown_.push(state.shownNs, state)) {
    TargetState s = state;
    s.shownNs = shown_.latest()->shownNs;
    shown_.push(s.shownNs, s);
  }
  return state.shownNs;
}

void SimulatedLcd::setLayout(const TargetLayout& layout) {
  std::lock_guard<std::mutex> lock(mutex_);
  layout_ = layout;
}

std::optional<TargetState> SimulatedLcd::stateAt(std::int64_t tNs) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto s = shown_.at(tNs)) return s;
  // Before the kept history: the oldest is the best we know only if nothing older was ever shown.
  return std::nullopt;
}

TargetLayout SimulatedLcd::layout() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return layout_;
}

}  // namespace mtp
