#pragma once
// Digital position readout (DRO) of the workbench: the stage position in stage coordinates from
// vision and from the encoders, the loop's following error, and the measurement's uncertainty σ,
// in large digits with units. Rows X, Y in µm and θ in mrad (inputs are µm / rad: Pose2 in stage
// axes, relative to the run's start).
//
// σ: the estimator's own per-frame σ when one is reported (setReportedSigma, column "σ
// (estimator)"); otherwise the running sample standard deviation of the last kSigmaWindow vision
// measurements taken while the stage is still (column "σ (still)"): the window restarts whenever
// an encoder moved more than kStillUm (kStillRad for θ) from where it was at the window's first
// measurement, and σ is shown from kSigmaMinSamples measurements on ("—" before). GUI thread.

#include <QWidget>
#include <array>
#include <optional>
#include <vector>

#include "mtp/geometry/Pose2.h"

class QLabel;

namespace mtp {

/// X / Y / θ readout: vision, encoder, following error, σ.
class PositionReadout : public QWidget {
  Q_OBJECT
 public:
  /// Vision measurements in the running σ.
  static constexpr int kSigmaWindow = 30;
  /// Measurements needed before a running σ is shown.
  static constexpr int kSigmaMinSamples = 5;
  /// Encoder travel (X/Y, µm) or rotation (θ, rad) that ends a still window.
  static constexpr double kStillUm = 0.5;
  static constexpr double kStillRad = 5e-6;

  /// Columns of the readout.
  enum class Column { Vision = 0, Encoder = 1, FollowingError = 2, Sigma = 3 };

  explicit PositionReadout(QWidget* parent = nullptr);

  /// One valid vision measurement of the stage position (stage axes, µm / rad), with the encoder
  /// reading at the same time (the still test of the running σ).
  void addVision(const Pose2& stage, const Pose2& encoderAtMeasurement);
  /// The encoders' stage position (stage axes, µm / rad).
  void showEncoder(const Pose2& stage);
  /// Command − the loop's position (stage axes, µm / rad).
  void showFollowingError(const Pose2& error);
  /// The estimator's σ of the latest measurement (stage axes, µm / rad), shown instead of the
  /// running σ; std::nullopt goes back to the running σ.
  void setReportedSigma(const std::optional<Pose2>& sigma);
  /// σ as shown: the reported one, else the running one (nullopt: not enough still measurements).
  std::optional<Pose2> sigma() const;
  /// Measurements in the current still window.
  int stillSamples() const { return static_cast<int>(window_.size()); }
  /// Blank readout ("—" everywhere) and an empty σ window, e.g. at the start of a run.
  void clear();

  /// Text of one cell (row 0 = X, 1 = Y, 2 = θ) as displayed, e.g. "12.34" (tests, screenshots).
  QString cellText(int row, Column column) const;

 private:
  void showPose(Column column, const std::optional<Pose2>& pose);
  std::optional<Pose2> runningSigma() const;

  std::array<std::array<QLabel*, 4>, 3> cells_{};
  QLabel* sigmaHeader_ = nullptr;
  std::vector<Pose2> window_;  ///< still vision measurements, oldest first (≤ kSigmaWindow)
  Pose2 windowEncoder_;        ///< encoder reading at the window's first measurement
  std::optional<Pose2> reported_;
};

}  // namespace mtp
