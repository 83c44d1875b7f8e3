// calibrationResults(): values with u and U = k·u, and checks against tolerances (see the header).
#include "mtp/calib/CalibrationResults.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "mtp/calib/CalibErrc.h"
#include "mtp/calib/CameraTargetCheck.h"

namespace mtp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A number at `key` of `j`; NaN when absent or not a number.
double num(const nlohmann::json& j, const char* key) {
  if (!j.is_object()) return kNaN;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

std::string fmtInt(double n) { return std::isfinite(n) ? std::to_string(static_cast<long long>(n)) : "?"; }

CalibrationValue value(std::string name, std::string unit, double v) {
  CalibrationValue c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.value = v;
  return c;
}

/// u as stated by the procedure (result key `uKey`), else undetermined with the spread shown.
CalibrationValue statedOrSpread(std::string name, std::string unit, const nlohmann::json& r, const char* key,
                                const char* uKey, const char* sigmaKey, const std::string& spreadLabel) {
  CalibrationValue c = value(std::move(name), std::move(unit), num(r, key));
  c.spread = num(r, sigmaKey);
  c.spreadLabel = spreadLabel;
  c.standardUncertainty = num(r, uKey);
  c.uncertaintyBasis = std::isfinite(c.standardUncertainty)
                           ? std::string("stated by the procedure (") + uKey + ")"
                           : std::string("standard error not stated by the procedure (field ") + uKey +
                                 " open); the spread of the frames is shown, it is not the uncertainty of the mean";
  return c;
}

CalibrationValue undetermined(std::string name, std::string unit, double v, std::string why) {
  CalibrationValue c = value(std::move(name), std::move(unit), v);
  c.uncertaintyBasis = std::move(why);
  return c;
}

/// Type A: mean of n independent repeats with spread s → u = s/√n (GUM eq. 5).
CalibrationValue typeA(std::string name, std::string unit, double mean, double s, double n, const std::string& what) {
  CalibrationValue c = value(std::move(name), std::move(unit), mean);
  c.spread = s;
  c.spreadLabel = what + " σ, n = " + fmtInt(n);
  if (s == 0 && n >= 2) {
    c.uncertaintyBasis = "undetermined: all " + fmtInt(n) + " " + what +
                         "s gave the same value (s = 0): the spread is below the resolution";
  } else if (std::isfinite(s) && n >= 2) {
    c.standardUncertainty = s / std::sqrt(n);
    c.uncertaintyBasis = "type A: s/√n of " + fmtInt(n) + " independent " + what + "s (GUM eq. 5)";
  } else {
    c.uncertaintyBasis = "undetermined: fewer than 2 " + what + "s";
  }
  return c;
}

const char* kNoStatedU = "undetermined: the procedure states no standard error for this estimate";

CalibrationCheck check(const CalibrationTolerance& t, double measured, std::string note = {}) {
  CalibrationCheck c;
  c.tolerance = t;
  c.measured = measured;
  c.note = std::move(note);
  if (!std::isfinite(measured) && measured != INFINITY) {
    c.verdict = CheckVerdict::NotEvaluated;
  } else {
    const bool pass = t.relation == ">=" ? measured >= t.limit : measured <= t.limit;
    c.verdict = pass ? CheckVerdict::Pass : CheckVerdict::Fail;
  }
  return c;
}

// ---- per kind: values, and the checks' measured figures by tolerance key

using Measured = std::map<std::string, std::pair<double, std::string>>;  // key → (measured, note)

void magnification(const nlohmann::json& r, std::vector<CalibrationValue>& values, Measured& m) {
  const double frames = num(r, "frames"), failed = num(r, "failed_frames");
  const std::string label = "per-frame σ, N = " + fmtInt(frames) + " frames";
  values.push_back(statedOrSpread("M⁻¹ (inverse magnification, eq. 4.36)", "1", r, "inv_magnification",
                                  "inv_magnification_u", "inv_magnification_sigma", label));
  values.push_back(statedOrSpread("V (LCD pitch, vertical; H fixed)", "µm", r, "lcd_pitch_v_um", "lcd_pitch_v_u_um",
                                  "lcd_pitch_v_sigma_um", label));
  const double invM = num(r, "inv_magnification"), invMu = num(r, "inv_magnification_u");
  // The per-frame spread: the reference dots' (result "dots") when the procedure reports them apart.
  const nlohmann::json dots = r.value("dots", nlohmann::json::object());
  const double perFrame = dots.is_object() && dots.contains("inv_magnification_sigma_per_frame")
                              ? num(dots, "inv_magnification_sigma_per_frame") / num(dots, "inv_magnification")
                              : num(r, "sigma_rel");
  m["inv_magnification_spread_rel"] = {perFrame, "per-frame σ of M⁻¹ / M⁻¹"};
  m["inv_magnification_expanded_rel"] = {
      std::isfinite(invMu) ? 2.0 * invMu / invM : kNaN,
      std::isfinite(invMu) ? "U(M⁻¹) / M⁻¹, k = 2" : "not evaluated: the procedure states no standard error"};
  m["failed_fraction"] = {frames + failed > 0 ? failed / (frames + failed) : kNaN,
                          fmtInt(failed) + " of " + fmtInt(frames + failed) + " frames failed"};
  const nlohmann::json cc = r.contains("cross_check") ? r["cross_check"] : nlohmann::json();
  const nlohmann::json lines = r.value("stepped_lines", nlohmann::json());
  if (cc.is_object()) {
    const double mx = num(cc, "inv_magnification_x"), my = num(cc, "inv_magnification_y");
    values.push_back(undetermined("M⁻¹ from the stepped target, X (cross-check)", "1", mx, kNoStatedU));
    values.push_back(undetermined("M⁻¹ from the stepped target, Y (cross-check)", "1", my, kNoStatedU));
    values.push_back(undetermined("affine fit residual (cross-check)", "px", num(cc, "affine_residual_rms_px"),
                                  "RMS of the fit residuals (a spread, not an uncertainty)"));
    m["cross_check_rel_diff"] = {std::max(std::abs(mx / invM - 1.0), std::abs(my / invM - 1.0)),
                                 "largest |M⁻¹(steps) / M⁻¹(dots) − 1| over X and Y"};
  } else if (lines.is_object() && dots.is_object()) {
    // M⁻¹ comes from the stepped lines; the reference dots are the independent second method.
    const double fromDots = num(dots, "inv_magnification");
    values.push_back(undetermined("M⁻¹ from the reference dots (second method)", "1", fromDots,
                                  "the dots carry the panel's fixed stripe-brightness error, not in a spread"));
    m["cross_check_rel_diff"] = {std::abs(fromDots / invM - 1.0), "|M⁻¹(dots) / M⁻¹(stepped lines) − 1|"};
  } else {
    m["cross_check_rel_diff"] = {kNaN, "not evaluated: no cross-check in this run"};
  }
}

void friction(const nlohmann::json& r, std::vector<CalibrationValue>& values, Measured& m) {
  const nlohmann::json thr = r.value("threshold_v", nlohmann::json::object());
  const nlohmann::json sig = r.value("sigma_v", nlohmann::json::object());
  const nlohmann::json hyst = r.value("hysteresis_v", nlohmann::json::object());
  const double ramps = num(r, "ramps");
  const double perDirection = thr.is_object() && !thr.empty() ? ramps / static_cast<double>(thr.size()) : kNaN;
  double maxU = kNaN, maxS = kNaN, maxH = kNaN;
  std::map<std::string, double> uOf;
  for (auto it = thr.begin(); thr.is_object() && it != thr.end(); ++it) {
    if (!it->is_number()) continue;
    CalibrationValue v = typeA("breakaway voltage " + it.key(), "V", it->get<double>(), num(sig, it.key().c_str()),
                               perDirection, "ramp");
    uOf[it.key()] = v.standardUncertainty;
    if (std::isfinite(v.standardUncertainty))
      maxU = std::isfinite(maxU) ? std::max(maxU, v.expandedUncertainty()) : v.expandedUncertainty();
    if (std::isfinite(v.spread)) maxS = std::isfinite(maxS) ? std::max(maxS, v.spread) : v.spread;
    values.push_back(std::move(v));
  }
  for (auto it = hyst.begin(); hyst.is_object() && it != hyst.end(); ++it) {
    if (!it->is_number()) continue;
    CalibrationValue v = value("hysteresis " + it.key() + " (breakaway + minus −)", "V", it->get<double>());
    const auto up = uOf.find(it.key() + "+"), down = uOf.find(it.key() + "-");
    if (up != uOf.end() && down != uOf.end() && std::isfinite(up->second) && std::isfinite(down->second)) {
      v.standardUncertainty = std::hypot(up->second, down->second);
      v.uncertaintyBasis = "√(u₊² + u₋²) of the two directions' means (independent ramps)";
    } else {
      v.uncertaintyBasis = "undetermined: a direction has fewer than 2 ramps";
    }
    maxH = std::isfinite(maxH) ? std::max(maxH, std::abs(v.value)) : std::abs(v.value);
    values.push_back(std::move(v));
  }
  CalibrationValue all =
      undetermined("proposed friction threshold (mean of all ramps)", "V", num(r, "proposed_threshold_v"),
                   "undetermined: the ramps of different directions are not repeats of one "
                   "quantity; see the per-direction values");
  all.spread = num(r, "proposed_sigma_v");
  all.spreadLabel = "σ over all " + fmtInt(ramps) + " ramps";
  values.push_back(std::move(all));
  m["threshold_expanded_v"] = {maxU, "largest U (k = 2) of the per-direction breakaway voltages"};
  m["threshold_spread_v"] = {maxS, "largest ramp-to-ramp σ of a direction"};
  m["hysteresis_abs_v"] = {maxH, "largest |hysteresis| of an axis"};
}

void sysid(const nlohmann::json& r, std::vector<CalibrationValue>& values, Measured& m) {
  const char* why = "undetermined: the identification states no parameter covariance";
  values.push_back(undetermined("ARX a1", "1", num(r, "a1"), why));
  values.push_back(undetermined("ARX a2", "1", num(r, "a2"), why));
  values.push_back(undetermined("ARX b0", "rad/V", num(r, "b0"), why));
  values.push_back(undetermined("fit on the held-out record", "%", num(r, "fit_percent"), "a figure of merit"));
  m["fit_percent_min"] = {num(r, "fit_percent"), "fit of the ARX model's free run on the held-out record"};
  const nlohmann::json mg = r.value("margins", nlohmann::json::object());
  // A margin key present with null: no crossover, the margin is unbounded (∞).
  auto margin = [&](const char* key, const char* name, const char* unit, const char* tolKey) {
    if (!mg.is_object() || !mg.contains(key)) {
      m[tolKey] = {kNaN, "not evaluated: margins not computed"};
      return;
    }
    const double v = mg[key].is_number() ? mg[key].get<double>() : INFINITY;
    values.push_back(undetermined(name, unit, v, "computed from the identified model (no uncertainty propagated)"));
    m[tolKey] = {v, mg[key].is_number() ? std::string("with Kp and delay of the run") : std::string("no crossover: ∞")};
  };
  margin("gain_margin_db", "gain margin of plant × Kp × delay", "dB", "gain_margin_db_min");
  margin("phase_margin_deg", "phase margin of plant × Kp × delay", "°", "phase_margin_deg_min");
}

void coaxial(const nlohmann::json& r, std::vector<CalibrationValue>& values, Measured& m) {
  const double k = num(r, "angles"), rms = num(r, "residual_rms_px");
  // Circle fit of K points evenly over a full turn with radial noise σ: the centre's covariance is
  // (2σ²/K)·I to first order (JᵀJ = diag(K/2, K/2, K)); σ from the residual with K − 3 degrees of freedom.
  const double s = k > 3 && std::isfinite(rms) ? rms * std::sqrt(k / (k - 3.0)) : kNaN;
  const double u = std::isfinite(s) ? s * std::sqrt(2.0 / k) : kNaN;
  const nlohmann::json off = r.value("axis_offset_px", nlohmann::json::array());
  const nlohmann::json offUm = r.value("axis_offset_um", nlohmann::json::array());
  const double umPerPx = off.size() == 2 && offUm.size() == 2 && off[0].is_number() && off[0].get<double>() != 0
                             ? offUm[0].get<double>() / off[0].get<double>()
                             : kNaN;
  for (int i = 0; i < 2 && off.size() == 2; ++i) {
    CalibrationValue v =
        value(std::string("rotation-axis offset from the principal point, ") + (i == 0 ? "u" : "v"), "px",
              off[static_cast<std::size_t>(i)].is_number() ? off[static_cast<std::size_t>(i)].get<double>() : kNaN);
    v.standardUncertainty = u;
    v.uncertaintyBasis = std::isfinite(u) ? "type A from the circle fit: s·√(2/K), K = " + fmtInt(k) +
                                                " angles, s = residual RMS·√(K/(K−3))"
                                          : "undetermined: fewer than 4 angles";
    values.push_back(v);
    if (std::isfinite(umPerPx)) {
      CalibrationValue w = v;
      w.name = std::string("rotation-axis offset in LCD µm, ") + (i == 0 ? "x" : "y");
      w.unit = "µm";
      w.value = offUm[static_cast<std::size_t>(i)].get<double>();
      w.standardUncertainty = u * std::abs(umPerPx);
      values.push_back(std::move(w));
    }
  }
  values.push_back(undetermined("circle fit residual", "px", rms, "RMS of the fit residuals (a spread)"));
  m["axis_offset_norm_px"] = {num(r, "axis_offset_norm_px"), "|offset| of the rotation axis"};
  m["residual_rms_px"] = {rms, "RMS residual of the circle fit"};
}

void cameraTarget(const nlohmann::json& r, std::vector<CalibrationValue>& values, Measured& m) {
  const std::string best = r.value("recommended_polarity", std::string());
  for (const char* pol : {"white_on_black", "black_on_white"}) {
    if (!r.contains(pol) || !r[pol].is_object()) continue;
    const nlohmann::json& p = r[pol];
    const std::string name = std::string(pol) == "white_on_black" ? "white on black" : "black on white";
    values.push_back(undetermined("contrast (eq. 4.8), " + name, "%", num(p, "contrast_percent"), kNoStatedU));
    values.push_back(undetermined("saturated pixels, " + name, "1", num(p, "saturated_fraction"), "a count ratio"));
    values.push_back(undetermined("focus: line σ, " + name, "px", num(p, "line_sigma_px"), kNoStatedU));
    if (best == pol) {
      m["contrast_percent_min"] = {num(p, "contrast_percent"), "recommended polarity (" + name + ")"};
      m["saturated_fraction"] = {num(p, "saturated_fraction"), "recommended polarity (" + name + ")"};
    }
  }
}

}  // namespace

std::string toString(CheckVerdict v) {
  switch (v) {
    case CheckVerdict::Pass:
      return "pass";
    case CheckVerdict::Fail:
      return "FAIL";
    case CheckVerdict::NotEvaluated:
      break;
  }
  return "not evaluated";
}

CheckVerdict CalibrationResults::overall() const {
  bool any = false;
  for (const auto& c : checks) {
    if (c.verdict == CheckVerdict::Fail) return CheckVerdict::Fail;
    any = any || c.verdict == CheckVerdict::Pass;
  }
  return any ? CheckVerdict::Pass : CheckVerdict::NotEvaluated;
}

nlohmann::json toJson(const CalibrationConditions& c) {
  return {{"operator", c.operatorName},
          {"temperature_c", std::isfinite(c.temperatureC) ? nlohmann::json(c.temperatureC) : nlohmann::json(nullptr)},
          {"notes", c.notes}};
}

CalibrationConditions calibrationConditionsFromJson(const nlohmann::json& j) {
  CalibrationConditions c;
  if (!j.is_object()) return c;
  if (j.contains("operator") && j["operator"].is_string()) c.operatorName = j["operator"].get<std::string>();
  if (j.contains("temperature_c") && j["temperature_c"].is_number()) c.temperatureC = j["temperature_c"].get<double>();
  if (j.contains("notes") && j["notes"].is_string()) c.notes = j["notes"].get<std::string>();
  return c;
}

CalibrationConditions mergeConditions(CalibrationConditions base, const CalibrationConditions& over) {
  if (!over.operatorName.empty()) base.operatorName = over.operatorName;
  if (std::isfinite(over.temperatureC)) base.temperatureC = over.temperatureC;
  if (!over.notes.empty()) base.notes = over.notes;
  return base;
}

std::vector<CalibrationTolerance> defaultCalibrationTolerances(const std::string& kind) {
  if (kind == "magnification")
    return {{"inv_magnification_expanded_rel", "expanded uncertainty of M⁻¹, relative", "<=", 5e-4, "1"},
            {"inv_magnification_spread_rel", "per-frame spread of M⁻¹, relative", "<=", 5e-4, "1"},
            {"cross_check_rel_diff", "M⁻¹ from the stepped target vs from the dots, relative", "<=", 2e-3, "1"},
            {"failed_fraction", "failed frames, fraction", "<=", 0.1, "1"}};
  if (kind == "friction")
    return {{"threshold_expanded_v", "expanded uncertainty of a breakaway voltage", "<=", 0.1, "V"},
            {"threshold_spread_v", "ramp-to-ramp spread of a breakaway voltage", "<=", 0.2, "V"},
            {"hysteresis_abs_v", "|hysteresis| of an axis", "<=", 1.0, "V"}};
  if (kind == "sysid")
    return {{"fit_percent_min", "fit on the held-out record", ">=", 80.0, "%"},
            {"gain_margin_db_min", "gain margin", ">=", 6.0, "dB"},
            {"phase_margin_deg_min", "phase margin", ">=", 30.0, "°"}};
  if (kind == "coaxial")
    return {{"axis_offset_norm_px", "|rotation-axis offset| from the principal point", "<=", 5.0, "px"},
            {"residual_rms_px", "circle fit residual, RMS", "<=", 0.1, "px"}};
  if (kind == "camera_target")
    return {
        {"contrast_percent_min", "contrast of the recommended polarity (eq. 4.8)", ">=", 50.0, "%"},
        // The exposure verdict's own threshold (CameraTargetOptions): one threshold, one wording.
        {"saturated_fraction", "saturated pixels, fraction", "<=", CameraTargetOptions{}.maxSaturatedFraction, "1"}};
  return {};
}

Result<CalibrationResults> calibrationResults(const std::string& kind, const nlohmann::json& result,
                                              const nlohmann::json& profile) {
  std::vector<CalibrationTolerance> tolerances = defaultCalibrationTolerances(kind);
  if (tolerances.empty())
    return Result<CalibrationResults>::fail(CalibErrc::CalibrationKind,
                                            "no results section for calibration kind '" + kind +
                                                "' (magnification, friction, sysid, coaxial, "
                                                "camera_target)");
  if (!result.is_object())
    return Result<CalibrationResults>::fail(CalibErrc::CalibrationResult,
                                            "the " + kind + " result is not a JSON object");
  const nlohmann::json* stated = nullptr;
  if (profile.is_object() && profile.contains("calibration_tolerances") &&
      profile["calibration_tolerances"].is_object() && profile["calibration_tolerances"].contains(kind))
    stated = &profile["calibration_tolerances"][kind];
  for (auto& t : tolerances) {
    if (!stated || !stated->is_object() || !stated->contains(t.key)) continue;
    const std::string where = "calibration_tolerances." + kind + "." + t.key;
    const nlohmann::json& v = (*stated)[t.key];
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      return Result<CalibrationResults>::fail(CalibErrc::CalibrationTolerance,
                                              "profile key '" + where + "' must be a finite number, got " + v.dump());
    t.limit = v.get<double>();
    t.source = "profile " + where;
  }
  CalibrationResults out;
  out.kind = kind;
  Measured measured;
  if (kind == "magnification") magnification(result, out.values, measured);
  if (kind == "friction") friction(result, out.values, measured);
  if (kind == "sysid") sysid(result, out.values, measured);
  if (kind == "coaxial") coaxial(result, out.values, measured);
  if (kind == "camera_target") cameraTarget(result, out.values, measured);
  for (const auto& t : tolerances) {
    const auto it = measured.find(t.key);
    if (it == measured.end())
      out.checks.push_back(check(t, kNaN, "not evaluated: not in the result"));
    else
      out.checks.push_back(check(t, it->second.first, it->second.second));
  }
  return out;
}

}  // namespace mtp
