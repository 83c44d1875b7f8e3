#pragma once
// A recorded run (.mtprun) prepared for the workbench's plots (File → Open run): the ticks
// decimated to one sample per RecordedRun::kStepS of run time, the same rate as the live plots.
// Positions: stage axes, µm, relative to the run's start (the simulation's truth when the file has
// it, else the encoders); voltages in V; ē of eq. 6.16–6.18 as the loop recorded it (NaN when not).

#include <QPointF>
#include <QString>
#include <cstddef>
#include <string>
#include <vector>

namespace mtp {

/// One run file, decimated for plotting.
struct RecordedRun {
  /// Plotted sample spacing, s (the live plots' 100 Hz).
  static constexpr double kStepS = 0.01;

  struct Sample {
    double tS = 0;   ///< run time from the first tick, s
    double xUm = 0;  ///< stage position (truth, else encoder)
    double yUm = 0;
    double desiredXUm = 0;  ///< commanded position
    double desiredYUm = 0;
    double correctionXUm = 0;  ///< d̄
    double correctionYUm = 0;
    double predictorErrorXUm = 0;  ///< ē (NaN = not recorded)
    double predictorErrorYUm = 0;
    double voltageX = 0;
    double voltageY = 0;
  };

  QString file;
  std::string pathName;
  std::string kind;
  std::string status;
  bool truth = false;           ///< positions are the simulation's truth (else encoders)
  std::size_t ticks = 0;        ///< ticks in the file
  double durationS = 0;         ///< last tick − first tick, s
  std::vector<Sample> samples;  ///< decimated, in time order
};

}  // namespace mtp
