#pragma once
// What a calibration procedure hands back: the headline numbers (the CLI's JSON), lines for people
// (mean ± σ), plots, the profile values it proposes and the figures that justify them. A value type:
// the CLI prints it, the wizards show it, CalibrationProfile.h turns it into a profile record.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mtp {

/// One curve of a calibration plot.
struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  bool scatter = false;  ///< points (true) or a line (false)
  bool operator==(const PlotSeries&) const = default;
};

/// One plot of a calibration result (what the wizard draws with QCustomPlot).
struct CalibrationPlot {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::vector<PlotSeries> series;
  bool logX = false;
  bool equalAspect = false;  ///< same units per pixel on both axes (e.g. an image-plane circle)
  bool operator==(const CalibrationPlot&) const = default;
};

/// One preflight check (before any motion): target visible, travel free, e-stop reset, …
struct PreflightCheck {
  std::string name;
  bool ok = false;
  std::string message;
  bool operator==(const PreflightCheck&) const = default;
};

/// The outcome of a finished procedure.
struct CalibrationReport {
  std::string kind;                                  ///< "magnification", "friction", …
  nlohmann::json result = nlohmann::json::object();  ///< headline numbers (CLI JSON)
  std::vector<std::string> summary;                  ///< lines for people, e.g. "M⁻¹ = 7.9001 ± 0.0004"
  std::vector<CalibrationPlot> plots;
  /// Dotted profile key → value to write when accepted (empty: a check that changes nothing).
  nlohmann::json profileValues = nlohmann::json::object();
  nlohmann::json figures = nlohmann::json::object();  ///< justifying figures stored with the record
  bool operator==(const CalibrationReport&) const = default;
};

}  // namespace mtp
