#pragma once
// The results section of a calibration report: from a procedure's headline numbers
// (CalibrationReport::result, also stored in the run file's "calibration_result" event) the
// values with their standard uncertainty u and expanded uncertainty U = k·u (k = 2, ≈ 95 % for a
// normal distribution; GUM 6.2/6.3), and the checks against stated tolerances (pass / fail / not
// evaluated). A value type built by a pure function; any thread.
//
// Uncertainty (GUM 4.2, type A): for a mean of n independent repeats with sample standard
// deviation s, u = s/√n (GUM eq. 5). Where a procedure's samples are not independent repeats, or
// it does not state a standard error, u is left undetermined (NaN) and the per-sample spread s is
// shown under its own name, never as u:
//  - magnification: the procedure reports the per-frame σ of M⁻¹ and V over N frames of one static
//    target (frames share the target and set-up, so σ/√N is not claimed); u is read from the
//    result's "inv_magnification_u" / "lcd_pitch_v_u_um" when the procedure provides them;
//  - friction: the breakaway voltage of each direction is the mean of independent ramps: u = s/√n
//    (undetermined when every ramp gave the same voltage, s = 0: the spread is below the resolution);
//  - sysid, coaxial, camera_target: estimates without a stated standard error: u undetermined.
//
// Tolerances: the profile's "calibration_tolerances": {"<kind>": {"<check key>": limit}} (keys
// below), else the defaults of defaultCalibrationTolerances(); the report names the source of each.

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mtp/base/Result.h"

namespace mtp {

/// One measured value of a calibration.
struct CalibrationValue {
  std::string name;  ///< for people, "M⁻¹ (inverse magnification)"
  std::string unit;  ///< "1", "µm", "V", "px", …
  double value = std::numeric_limits<double>::quiet_NaN();
  /// Standard uncertainty u (same unit); NaN when undetermined (see uncertaintyBasis).
  double standardUncertainty = std::numeric_limits<double>::quiet_NaN();
  double coverageK = 2.0;        ///< U = k·u
  std::string uncertaintyBasis;  ///< how u was evaluated, or why it is not ("type A, s/√n, n = 5")
  /// Spread of the individual samples (sample σ, n − 1) when known; NaN otherwise. Not u.
  double spread = std::numeric_limits<double>::quiet_NaN();
  std::string spreadLabel;  ///< "per-frame σ, N = 50 frames"
  double expandedUncertainty() const { return coverageK * standardUncertainty; }
};

/// A tolerance a check compares against.
struct CalibrationTolerance {
  std::string key;       ///< "cross_check_rel_diff" (key in calibration_tolerances.<kind>)
  std::string name;      ///< for people
  std::string relation;  ///< "<=" (measured ≤ limit passes) or ">=" (measured ≥ limit passes)
  double limit = 0;
  std::string unit;
  std::string source = "default";  ///< "default" or "profile calibration_tolerances.<kind>.<key>"
  bool operator==(const CalibrationTolerance&) const = default;
};

/// Who measured and in what environment, entered by the operator (the wizard's results page,
/// `mtp calibrate` / `mtp report --operator … --temperature-c … --notes …`) and stored with the
/// run file's parameters as "conditions": {"operator", "temperature_c", "notes"}.
struct CalibrationConditions {
  std::string operatorName;
  double temperatureC = std::numeric_limits<double>::quiet_NaN();  ///< ambient, °C; NaN: not entered
  std::string notes;
  bool empty() const { return operatorName.empty() && !std::isfinite(temperatureC) && notes.empty(); }
};
/// {"operator", "temperature_c" (null when not entered), "notes"}.
nlohmann::json toJson(const CalibrationConditions& c);
/// The fields of `j` (an object; missing or mistyped fields stay empty).
CalibrationConditions calibrationConditionsFromJson(const nlohmann::json& j);
/// `base` with every field that `over` has entered replacing base's.
CalibrationConditions mergeConditions(CalibrationConditions base, const CalibrationConditions& over);

/// Outcome of one check.
enum class CheckVerdict { Pass, Fail, NotEvaluated };
std::string toString(CheckVerdict v);

/// A measured quantity against its tolerance.
struct CalibrationCheck {
  CalibrationTolerance tolerance;
  double measured = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not evaluated
  CheckVerdict verdict = CheckVerdict::NotEvaluated;
  std::string note;  ///< why not evaluated, or what was compared
};

/// The results section of one calibration.
struct CalibrationResults {
  std::string kind;
  std::vector<CalibrationValue> values;
  std::vector<CalibrationCheck> checks;
  /// Fail when any check fails; Pass when every evaluated check passes and at least one was
  /// evaluated; NotEvaluated otherwise.
  CheckVerdict overall() const;
};

/// The default tolerances of `kind` (empty for an unknown kind).
std::vector<CalibrationTolerance> defaultCalibrationTolerances(const std::string& kind);

/// Values and checks of a `kind` calibration from its `result` JSON, with the tolerances of
/// `profile`'s "calibration_tolerances.<kind>" overriding the defaults (`profile` may be any JSON;
/// a missing key means the default). Errors CalibErrc::CalibrationKind for an unknown kind,
/// CalibErrc::CalibrationTolerance naming the key when a profile tolerance is not a finite number,
/// CalibErrc::CalibrationResult when `result` is not an object.
Result<CalibrationResults> calibrationResults(const std::string& kind, const nlohmann::json& result,
                                              const nlohmann::json& profile = nlohmann::json::object());

}  // namespace mtp
