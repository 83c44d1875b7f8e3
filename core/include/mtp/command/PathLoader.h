#pragma once
// Loading path plans from text: CSV (t_s, x_um, y_um[, theta_rad]) and a G-code subset.
// I/O boundary: errors come back as Result with the 1-based line number in the message.

#include <filesystem>
#include <string>

#include "mtp/base/Result.h"
#include "mtp/command/PathLimits.h"
#include "mtp/command/PathPlan.h"

namespace mtp {

// Every parser checks each line against `limits` (travel from the start, duration, point count)
// before it generates the line's samples: a short file cannot make it allocate or loop without
// bound; the error names the line and the limit. Speed and acceleration are checkPathLimits' job.

/// Parses CSV text: optional header line, columns t_s, x_um, y_um[, theta_rad]; '#' comments.
Result<PathPlan> parsePathCsv(const std::string& text, const std::string& name = "csv",
                              const PathLimits& limits = PathLimits{});
/// G-code subset: G0 (rapid, `rapidUmS`), G1 (linear at F), G2/G3 (arcs with I J, XY plane),
/// G4 P<s> (dwell), G20/G21 (inch/mm), G90/G91 (absolute/relative), F (mm/min, or in/min with G20).
/// Coordinates in mm (G21, default) are converted to µm.
/// Travel is from the origin (G-code starts there); an arc's whole circle must fit the travel.
Result<PathPlan> parseGcode(const std::string& text, const std::string& name = "gcode", double rapidUmS = 2000.0,
                            double sampleDtS = 0.01, const PathLimits& limits = PathLimits{});
/// Loads FILE by extension: .csv → CSV, .nc/.gcode/.ngc/.tap → G-code.
Result<PathPlan> loadPathFile(const std::filesystem::path& file, const PathLimits& limits = PathLimits{});

}  // namespace mtp
