#pragma once
// Loading path plans from text: CSV (t_s, x_um, y_um[, theta_rad]) and a G-code subset.
// I/O boundary: errors come back as Result with the 1-based line number in the message.

#include <filesystem>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/command/PathPlan.h"

namespace mtp {

/// Parses CSV text: optional header line, columns t_s, x_um, y_um[, theta_rad]; '#' comments.
Result<PathPlan> parsePathCsv(const std::string& text, const std::string& name = "csv");
/// G-code subset: G0 (rapid, `rapidUmS`), G1 (linear at F), G2/G3 (arcs with I J, XY plane),
/// G4 P<s> (dwell), G20/G21 (inch/mm), G90/G91 (absolute/relative), F (mm/min, or in/min with G20).
/// Coordinates in mm (G21, default) are converted to µm.
Result<PathPlan> parseGcode(const std::string& text, const std::string& name = "gcode", double rapidUmS = 2000.0,
                            double sampleDtS = 0.01);
/// Loads FILE by extension: .csv → CSV, .nc/.gcode/.ngc/.tap → G-code.
Result<PathPlan> loadPathFile(const std::filesystem::path& file);

}  // namespace mtp
