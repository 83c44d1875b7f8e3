#pragma once
// XY plot of the run: the desired path (static), the actual stage path (live, last windowS() s) and
// the target's position on the LCD (live). All in µm; y drawn downwards is not applied — the plot
// uses the stage frame with y up, as the dissertation's XY figures (Fig 6.30). GUI thread.

#include <vector>

#include "mtp/widgets/LivePlot.h"

class QCPCurve;

namespace mtp {

/// Desired vs actual XY path and the target position.
class PathPlot : public LivePlot {
  Q_OBJECT
 public:
  explicit PathPlot(QWidget* parent = nullptr);

  /// The planned path, µm (replaces the previous one; kept by clear()).
  void setDesiredPath(const std::vector<QPointF>& pathUm);
  /// Actual stage position at run time tS, µm.
  void appendActual(double tS, double xUm, double yUm);
  /// Position of the target shown on the LCD (commanded through the target), µm.
  void appendTarget(double tS, double xUm, double yUm);

  int desiredCount() const;
  void clear() override;
  void refresh() override;
  int pointCount() const override;
  QString visibleCsv() const override;

 private:
  QCPCurve* desired_;
  QCPCurve* actual_;
  QCPCurve* target_;
  double latestT_ = 0;
  bool dirty_ = false;
  bool autoRange_ = true;
};

}  // namespace mtp
