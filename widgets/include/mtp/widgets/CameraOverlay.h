#pragma once
// What the camera view draws over a frame: the estimator's intermediate results in image pixels
// (u right, v down, pixel centres at integers; DESIGN.md "Conventions") and the pose with units.

#include <QLineF>
#include <QPointF>
#include <QString>
#include <vector>

namespace mtp {

/// Display copy of one estimate's debug data (transition points, fitted lines, intersection, dots, pose).
struct CameraOverlay {
  bool valid = false;                     ///< false: nothing to draw (no estimate for this frame)
  std::vector<QPointF> transitionPoints;  ///< px
  std::vector<QLineF> fittedLines;        ///< px, clipped to the frame by the producer or not at all
  QPointF intersection;                   ///< px
  bool hasIntersection = false;
  std::vector<QPointF> dots;  ///< reference dots, px
  double xUm = 0;             ///< pose of the target, µm (LCD frame)
  double yUm = 0;
  double thetaRad = 0;
  QString note;  ///< e.g. an estimator error message

  bool operator==(const CameraOverlay&) const = default;
};

}  // namespace mtp
