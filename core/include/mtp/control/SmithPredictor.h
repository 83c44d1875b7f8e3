#pragma once
// Smith predictor for delayed, intermittent vision feedback (Fig 5.9, eq. 5.12, Fig 6.13):
//   ŝ_i = x̂_i + d̄,   d̄ = x̄_meas − x̂(t_exposure)
// The model x̂ runs at the controller rate. Every tick's model output is kept in a fixed ring buffer
// (allocated once at construction) so that when a measurement arrives late, the correction is taken
// against the model at the measurement's own exposure time (linear interpolation between ticks) and
// then held until the next measurement. reinitialise() sets the model state when the target moves on
// the LCD (eq. 6.11). Model variants: linear, friction threshold (states held while |V| < V_th,
// § "Modeling and Operation at Low Speeds"), encoder-aided (eq. 6.14: states held while ΔEN = 0).
// Times are steady-clock nanoseconds supplied by the caller (no clock inside). Not thread-safe: it
// lives on the control thread; measurements are handed over by the runtime.

#include <cstdint>
#include <vector>

#include "mtp/base/Result.h"
#include "mtp/control/AugmentedStability.h"
#include "mtp/control/MotorModel.h"
#include "mtp/control/StateSpace2.h"

namespace mtp {

/// Which model Ĝ drives x̂.
enum class PredictorVariant { Linear, FrictionThreshold, EncoderAided };

/// Predictor parameters.
struct SmithPredictorParams {
  PlantModel model;                     ///< Ĝ (default: ARX eq. 5.10)
  double dtS = 0.001;                   ///< controller period
  double outputPerRad = kLcamUmPerRad;  ///< x̂ = outputPerRad·θ̂ (µm for a leadscrew axis)
  PredictorVariant variant = PredictorVariant::Linear;
  double frictionThresholdV = 1.25;  ///< FrictionThreshold variant
  int historyTicks = 4096;           ///< ring buffer length (≥ 2); exposures older than this fail
  bool operator==(const SmithPredictorParams&) const = default;
};

/// Multi-rate Smith predictor of one axis.
class SmithPredictor {
 public:
  explicit SmithPredictor(const SmithPredictorParams& params = {});

  /// Advances the model by one tick with the voltage applied during it; `timeNs` is the end of the
  /// tick (when x̂ is valid). `encoderCounts` is only read by the EncoderAided variant.
  void step(double volts, std::int64_t timeNs, std::int64_t encoderCounts = 0);
  /// d̄ = measured − x̂(exposureTimeNs), held from now on. Fails (and leaves d̄ unchanged) when the
  /// exposure time is before the buffered history, after the latest tick, or the value is not finite.
  Status applyMeasurement(double measured, std::int64_t exposureTimeNs);
  /// x̂ at a past time within the history (linear interpolation between ticks).
  Result<double> modelAt(std::int64_t timeNs) const;
  /// Eq. 6.11: model state set to x̂ = position, dx̂/dt = velocity (output units); d̄ kept. The history
  /// already recorded is not rewritten (exposures before the move are compared with the old model).
  void reinitialise(double position, double velocity = 0.0);
  /// Clears state, history and correction; time restarts at the next step().
  void reset();

  double modelOutput() const { return params_.outputPerRad * x_(0); }  ///< x̂
  double correction() const { return correction_; }                    ///< d̄
  double feedback() const { return modelOutput() + correction_; }      ///< ŝ = x̂ + d̄
  bool hasMeasurement() const { return hasMeasurement_; }
  const StateSpace2& discreteModel() const { return ss_; }
  /// Eq. 5.14-5.15 for a proportional loop gain through this model.
  AugmentedStability stability(double loopGain) const;
  const SmithPredictorParams& params() const { return params_; }

 private:
  struct Sample {
    std::int64_t timeNs;
    double value;
  };
  SmithPredictorParams params_;
  StateSpace2 ss_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  std::vector<Sample> history_;
  int head_ = 0;   // index of the next slot to write
  int count_ = 0;  // valid samples
  double correction_ = 0.0;
  bool hasMeasurement_ = false;
  std::int64_t lastEncoder_ = 0;
  bool hasEncoder_ = false;
};

}  // namespace mtp
