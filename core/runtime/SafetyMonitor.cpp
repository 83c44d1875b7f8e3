#include "mtp/runtime/SafetyMonitor.h"

#include <algorithm>
#include <cmath>

#include "mtp/hw/StageDriver.h"

namespace mtp {
namespace {

constexpr std::uint32_t kLimitBits = static_cast<std::uint32_t>(StageFault::LimitX) |
                                     static_cast<std::uint32_t>(StageFault::LimitY) |
                                     static_cast<std::uint32_t>(StageFault::LimitTheta);
constexpr std::uint32_t kLinkBits =
    static_cast<std::uint32_t>(StageFault::Link) | static_cast<std::uint32_t>(StageFault::Watchdog);

/// One rule: the fault, whether it is checked only while the loop drives, and its test.
struct Rule {
  Fault fault;
  bool onlyWhileDriving;
  bool (*fires)(const SafetyRules&, const SafetyInputs&);
};

constexpr Rule kRules[] = {
    {Fault::TravelLimit, false,
     [](const SafetyRules& r, const SafetyInputs& in) {
       return std::abs(in.encoder[0]) > r.limits.path.travelXUm || std::abs(in.encoder[1]) > r.limits.path.travelYUm ||
              (in.stageFaults & kLimitBits) != 0;
     }},
    {Fault::StageLink, false,
     [](const SafetyRules&, const SafetyInputs& in) { return (in.stageFaults & kLinkBits) != 0; }},
    {Fault::Hardware, false,
     [](const SafetyRules&, const SafetyInputs& in) { return (in.stageFaults & ~(kLimitBits | kLinkBits)) != 0; }},
    {Fault::Overrun, false,
     [](const SafetyRules& r, const SafetyInputs& in) {
       return r.maxMissedTicks > 0 && in.consecutiveMissed >= r.maxMissedTicks;
     }},
    {Fault::FollowingError, true,
     [](const SafetyRules& r, const SafetyInputs& in) {
       const double fe = r.limits.followingErrorUm;
       return fe > 0 && (std::abs(in.errorUm[0]) > fe || std::abs(in.errorUm[1]) > fe);
     }},
    {Fault::VisionLoss, true,
     [](const SafetyRules& r, const SafetyInputs& in) {
       return in.visionFeedback && r.visionLossS > 0 && static_cast<double>(in.sinceValidNs) * 1e-9 > r.visionLossS;
     }},
    // Blind travel: the time bound alone lets a fast stage move visionLossS · speed unseen.
    {Fault::VisionLoss, true,
     [](const SafetyRules& r, const SafetyInputs& in) {
       return in.visionFeedback && r.visionLossUm > 0 && in.blindTravelUm > r.visionLossUm;
     }},
    // The loop trusts the camera; the encoders check it: the axis position behind the vision
    // feedback must stay near the encoder reading.
    {Fault::VisionEncoderMismatch, true,
     [](const SafetyRules& r, const SafetyInputs& in) {
       const double lim = r.limits.visionEncoderUm;
       return in.visionFeedback && lim > 0 &&
              (std::abs(in.visionPositionUm[0] - in.encoder[0]) > lim ||
               std::abs(in.visionPositionUm[1] - in.encoder[1]) > lim);
     }},
};

}  // namespace

std::uint32_t SafetyMonitor::check(const SafetyInputs& in) const {
  std::uint32_t fired = 0;
  for (const Rule& rule : kRules) {
    if (rule.onlyWhileDriving && !in.driving) continue;
    if (rule.fires(rules_, in)) fired |= bit(rule.fault);
  }
  return fired;
}

SafetyRules SafetyRules::forRun(const RunConfig& config, const PathPlan& relative) {
  SafetyRules rules{config.safety, 0.0, static_cast<std::uint64_t>(std::max(0, config.safety.maxMissedTicks))};
  if (config.vision != VisionMode::Ideal && config.safety.visionLossS > 0)
    rules.visionLossS = std::max(config.safety.visionLossS, 3.0 / config.visionHz + config.latencyS + 0.1);
  if (config.vision != VisionMode::Ideal && config.safety.visionLossUm > 0) {
    // Never below what the path itself covers between two good frames.
    double peakUmS = 0;
    for (std::size_t i = 1; i < relative.points.size(); ++i) {
      const PathPoint &a = relative.points[i - 1], &b = relative.points[i];
      peakUmS = std::max(peakUmS, std::hypot(b.xUm - a.xUm, b.yUm - a.yUm) / (b.tS - a.tS));
    }
    const double tail = config.cameraSource.empty() ? 0.0 : kHardwareCameraTailS;
    rules.visionLossUm =
        std::max(config.safety.visionLossUm, peakUmS * (2.0 / config.visionHz + config.latencyS + tail));
  }
  return rules;
}

}  // namespace mtp
