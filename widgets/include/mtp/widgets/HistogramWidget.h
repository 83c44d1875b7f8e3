#pragma once
// Grey-level histogram of the current camera frame (log counts) with I_min/I_max markers. GUI thread.

#include <QWidget>

#include "mtp/widgets/FrameHistogram.h"

namespace mtp {

/// Paints a FrameHistogram histogram; the top bin turns red when the frame saturates.
class HistogramWidget : public QWidget {
  Q_OBJECT
 public:
  explicit HistogramWidget(QWidget* parent = nullptr);
  void setStatistics(const FrameHistogram& stats);
  const FrameHistogram& statistics() const { return stats_; }
  QSize sizeHint() const override { return {256, 90}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  FrameHistogram stats_;
};

}  // namespace mtp
