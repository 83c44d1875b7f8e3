#include "mtp/runtime/RunConfig.h"

#include <algorithm>

namespace mtp {

double visionBlockRateHz(const RunConfig& c) {
  double fvb = c.vision == VisionMode::Ideal ? c.controlHz : c.visionHz;
  if (c.vision != VisionMode::Ideal && c.threading == VisionThreading::SingleLifo && c.latencyS > 0)
    fvb = std::min(fvb, 1.0 / c.latencyS);
  return fvb;
}

double targetPatternRateHz(const RunConfig& c) {
  return c.targetHz > 0 ? c.targetHz : std::min(0.95 * visionBlockRateHz(c), 100.0);
}

std::string toString(CommandProtocol p) { return p == CommandProtocol::Hybrid ? "hybrid" : "digital-code"; }

std::string toString(VisionMode v) {
  switch (v) {
    case VisionMode::Ideal:
      return "ideal";
    case VisionMode::Render:
      return "render";
    case VisionMode::Model:
      return "model";
  }
  return "unknown";
}

std::string toString(FeedbackSource f) { return f == FeedbackSource::Vision ? "vision" : "encoder"; }

}  // namespace mtp
