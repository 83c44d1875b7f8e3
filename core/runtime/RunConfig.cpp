#include "mtp/runtime/RunConfig.h"

namespace mtp {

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
