#pragma once
// Where the host's target goes: the GUI's fullscreen target window, or the synthetic camera's scene.
// Contract: show() is called by the host role (any one thread), must not block for long (queue the
// state, paint later); the implementation reports when the image is actually visible by returning
// the time it will be shown (monotonic ns), or the call time when it cannot know better.

#include <cstdint>

#include "mtp/target/TargetState.h"

namespace mtp {

/// Receives target images from the host role.
class TargetSink {
 public:
  virtual ~TargetSink() = default;
  /// Presents `state`; returns the monotonic time (ns) at which it is (or will be) visible.
  virtual std::int64_t show(const TargetState& state) = 0;
};

}  // namespace mtp
