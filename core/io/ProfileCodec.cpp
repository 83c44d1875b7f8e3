#include "mtp/io/ProfileCodec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "mtp/io/IoErrc.h"
#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/JsonFields.h"

namespace mtp {
namespace {

using nlohmann::json;

constexpr const char* kAxisKeys[] = {"x", "y", "theta"};
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxCameraPixels = 50e6;   // the estimators refuse larger frames
constexpr double kArxPoleTolerance = 1e-3;  // eq. 5.10 rounded has its integrator at z = 1.0000865
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(8);
  os << v;
  return os.str();
}

std::optional<double> optIn(const JsonFields& f, const char* key, double lo, double hi) {
  if (!f.has(key)) return std::nullopt;
  return f.inRange(key, lo, hi);
}
std::optional<double> optPositive(const JsonFields& f, const char* key, double hi) {
  if (!f.has(key)) return std::nullopt;
  return f.positiveUpTo(key, hi);
}
std::optional<bool> optBool(const JsonFields& f, const char* key) {
  if (!f.has(key)) return std::nullopt;
  return f.boolean(key, false);
}

// ---- optical sections (DESIGN.md contract) -------------------------------------------------------

// "target.offset_code" (embedded digital code, chapter 6, Table 6.1; layout in target/OffsetCode.h):
// {"enabled", "x_start_dx", "x_start_dy", "y_start_dx", "y_start_dy" (whole LCD pixels from the
// intersection pixel), "x_word_bits", "y_word_bits", "step_um" (µm per code unit), "intensity"
// (0-255)}; every key optional, absent keys keep the defaults. The step must leave at least one
// code per axis (step < stripe pitch H/3 and < V).
OffsetCodeLayout readOffsetCode(const JsonFields& target, const LcdGeometry& lcd) {
  OffsetCodeLayout c;
  if (!target.has("offset_code")) return c;
  const JsonFields o = target.object("offset_code");
  static const char* const kKeys[] = {"enabled",     "x_start_dx",  "x_start_dy", "y_start_dx", "y_start_dy",
                                      "x_word_bits", "y_word_bits", "step_um",    "intensity"};
  for (auto it = o.json().begin(); it != o.json().end(); ++it) {
    if (std::none_of(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return it.key() == k; }))
      throw ConfigError(o.keyPath(it.key()),
                        "unknown offset-code key (known: enabled, x_start_dx, x_start_dy, "
                        "y_start_dx, y_start_dy, x_word_bits, y_word_bits, step_um, intensity)");
  }
  c.enabled = o.boolean("enabled", c.enabled);
  c.xStartDx = o.integerIn("x_start_dx", -64, 64, c.xStartDx);
  c.xStartDy = o.integerIn("x_start_dy", -64, 64, c.xStartDy);
  c.yStartDx = o.integerIn("y_start_dx", -64, 64, c.yStartDx);
  c.yStartDy = o.integerIn("y_start_dy", -64, 64, c.yStartDy);
  c.xWordBits = o.integerIn("x_word_bits", 1, 16, c.xWordBits);
  c.yWordBits = o.integerIn("y_word_bits", 1, 16, c.yWordBits);
  c.stepUm = o.positive("step_um", c.stepUm);
  if (c.stepUm >= lcd.stripePitchUm() || c.stepUm >= lcd.pitchVUm)
    throw ConfigError(o.keyPath("step_um"),
                      "must be smaller than the stripe pitch (H/3) and the row pitch V, so "
                      "that at least one code exists per axis");
  c.intensity = o.integerIn("intensity", 0, 255, c.intensity);
  return c;
}

void decodeOptical(const JsonFields& root, Setup& s) {
  const JsonFields cam = root.object("camera");
  s.camera.width = cam.integerIn("width", 1, 20000);
  s.camera.height = cam.integerIn("height", 1, 20000);
  if (static_cast<double>(s.camera.width) * s.camera.height > kMaxCameraPixels)
    throw ConfigError(cam.keyPath("height"), std::to_string(s.camera.width) + " × " + std::to_string(s.camera.height) +
                                                 " px is above the 50 Mpx the estimators accept");
  s.camera.pixelUm = cam.inRange("pixel_um", 0.1, 100.0);
  s.camera.mirror = cam.boolean("mirror", false);

  const JsonFields lcd = root.object("lcd");
  s.lcd.pitchHUm = lcd.inRange("pitch_h_um", 1.0, 10000.0);
  s.lcd.pitchVUm = lcd.inRange("pitch_v_um", 1.0, 10000.0);
  s.lcd.order = lcd.choice("subpixel_order", {"RGB", "BGR"}) == "RGB" ? SubpixelOrder::RGB : SubpixelOrder::BGR;
  s.lcd.stripeFill = lcd.inRange("stripe_fill", 0.05, 1.0, s.lcd.stripeFill);
  s.lcd.rowFill = lcd.inRange("row_fill", 0.05, 1.0, s.lcd.rowFill);
  s.lcd.columns = lcd.integerIn("columns", 1, 20000, s.lcd.columns);
  s.lcd.rows = lcd.integerIn("rows", 1, 20000, s.lcd.rows);

  const JsonFields optics = root.object("optics");
  s.camera.invMagnification = optics.inRange("inv_magnification", 1e-3, 1e3);

  const JsonFields target = root.object("target");
  s.target.pattern = *targetPatternFromName(target.choice("pattern", {"crosshair", "checker", "grid"}));
  s.target.polarity =
      target.choice("polarity", {"white_on_black", "black_on_white"}, "white_on_black") == "white_on_black"
          ? TargetPolarity::WhiteOnBlack
          : TargetPolarity::BlackOnWhite;
  s.target.referenceElements.clear();
  if (target.has("reference_elements")) {
    const auto& refs = target.raw("reference_elements");
    const std::string key = target.keyPath("reference_elements");
    if (!refs.is_array()) throw ConfigError(key, std::string("expected an array, found ") + refs.type_name());
    if (refs.size() != 0 && refs.size() != 4)
      throw ConfigError(key, "expected 4 reference elements (or none), found " + std::to_string(refs.size()));
    for (std::size_t i = 0; i < refs.size(); ++i) {
      const auto& e = refs[i];
      const std::string ekey = key + "[" + std::to_string(i) + "]";
      if (!e.is_array() || e.size() != 2 || !e[0].is_number_integer() || !e[1].is_number_integer())
        throw ConfigError(ekey, "expected [dx, dy] in whole LCD pixels");
      for (const auto& c : e)  // as doubles: 2^64 − 1 must not wrap to −1
        if (!(c.get<double>() >= -1000 && c.get<double>() <= 1000))
          throw ConfigError(ekey, "offset " + c.dump() + " is beyond ±1000 LCD pixels from the intersection");
      s.target.referenceElements.push_back({e[0].get<int>(), e[1].get<int>()});
    }
  } else if (s.target.pattern == TargetPattern::Crosshair) {
    s.target.referenceElements = TargetLayout{}.referenceElements;
  }
  s.target.offsetCode = readOffsetCode(target, s.lcd);
}

// ---- stage, controller, safety (ProfileSections.h) ----------------------------------------------

// Largest pole magnitude of 1 + a1 z⁻¹ + a2 z⁻² (roots of z² + a1 z + a2).
double arxPoleMagnitude(const ArxParams& m) {
  const double d = m.a1 * m.a1 - 4 * m.a2;
  if (d < 0) return std::sqrt(m.a2);
  const double r = std::sqrt(d);
  return std::max(std::abs((-m.a1 + r) / 2), std::abs((-m.a1 - r) / 2));
}

// "stage.<axis>.arx" (eq. 5.8: a1, a2 dimensionless, b0 in rad/V per sample, dt_s in s). The model
// must be the motor of eq. 5.9 (α, β > 0): 0 < a2 < 1 and b0 > 0; a1 ≈ −1 − a2 is not enforced (a
// fitted a1 is free) but must lie in [−3, 0], and the model may not grow faster than rounding
// allows (poles |z| ≤ 1 + 1e-3).
std::optional<ArxParams> decodeArx(const JsonFields& stage, const char* axis) {
  if (!stage.has(axis)) return std::nullopt;
  const JsonFields a = stage.object(axis);
  if (!a.has("arx")) return std::nullopt;
  const JsonFields arx = a.object("arx");
  ArxParams m;
  m.a1 = arx.inRange("a1", -3.0, 0.0, m.a1);
  m.a2 = arx.number("a2", m.a2);
  if (!(m.a2 > 0 && m.a2 < 1))
    throw ConfigError(arx.keyPath("a2"),
                      "must lie in (0, 1) for a motor model (eq. 5.9: a2 = 1/(1 + αΔt)), found " + fmt(m.a2));
  m.b0 = arx.positiveUpTo("b0", 1.0, m.b0);
  m.dtS = arx.inRange("dt_s", 1e-6, 1.0, m.dtS);
  const double pole = arxPoleMagnitude(m);
  if (pole > 1 + kArxPoleTolerance)
    throw ConfigError(stage.keyPath(axis) + ".arx",
                      "unstable model: a pole at |z| = " + fmt(pole) +
                          " (a motor has its integrator at z = 1 and its mechanical pole at a2 < 1; "
                          "allowed up to 1 + 1e-3)");
  return m;
}

StageSection decodeStage(const JsonFields& root) {
  StageSection st;
  const JsonFields stage = root.object("stage", true);
  st.arx[0] = decodeArx(stage, "x");
  st.arx[1] = decodeArx(stage, "y");
  if (stage.has("geometric_errors")) {
    const JsonFields g = stage.object("geometric_errors");
    StageGeometricErrors e;
    e.pitchAmplitudeXUm = g.inRange("pitch_amplitude_x_um", -1000, 1000, e.pitchAmplitudeXUm);
    e.pitchAmplitudeYUm = g.inRange("pitch_amplitude_y_um", -1000, 1000, e.pitchAmplitudeYUm);
    e.pitchPeriodUm = g.positiveUpTo("pitch_period_um", 1e6, e.pitchPeriodUm);
    e.pitchPhaseRad = g.inRange("pitch_phase_rad", -2 * kPi, 2 * kPi, e.pitchPhaseRad);
    e.cumulativeXPpm = g.inRange("cumulative_x_ppm", -1e5, 1e5, e.cumulativeXPpm);
    e.cumulativeYPpm = g.inRange("cumulative_y_ppm", -1e5, 1e5, e.cumulativeYPpm);
    e.squarenessRad = g.inRange("squareness_rad", -0.1, 0.1, e.squarenessRad);
    e.thermalDriftXUm = g.inRange("thermal_drift_x_um", -1e4, 1e4, e.thermalDriftXUm);
    e.thermalDriftYUm = g.inRange("thermal_drift_y_um", -1e4, 1e4, e.thermalDriftYUm);
    e.thermalTimeConstantS = g.positiveUpTo("thermal_time_constant_s", 1e7, e.thermalTimeConstantS);
    st.geometricErrors = e;
  }
  st.encoderCountsPerRev = optPositive(stage, "encoder_counts_per_rev", 1e9);
  return st;
}

AxisGainsSection decodeGains(const JsonFields& c, const char* key) {
  AxisGainsSection g;
  if (!c.has(key)) return g;
  const JsonFields a = c.object(key);
  g.kp = optIn(a, "kp", 0, 1000);
  g.tiS = optIn(a, "ti_s", 0, 1e6);
  g.tdS = optIn(a, "td_s", 0, 1e6);
  g.derivativeFilterS = optIn(a, "derivative_filter_s", 0, 10);
  g.integralResetUm = optIn(a, "integral_reset_um", 0, 1e12);
  g.leadS = optIn(a, "lead_s", 0, 1e3);
  g.lagS = optIn(a, "lag_s", 0, 1e3);
  g.velocityFeedforward = optIn(a, "velocity_feedforward", 0, 2);
  return g;
}

ControllerSection decodeController(const JsonFields& root) {
  ControllerSection cs;
  const JsonFields c = root.object("controller", true);
  cs.saturationV = optPositive(c, "saturation_v", 100);
  cs.encoderAidedModel = optBool(c, "encoder_aided_model");
  for (int a = 0; a < 3; ++a) cs.axis[a] = decodeGains(c, kAxisKeys[a]);
  if (c.has("friction_threshold_v")) {
    const double sat = cs.saturationV.value_or(kDriveSaturationV);
    const double v = c.number("friction_threshold_v");
    if (!(v > 0 && v < sat))
      throw ConfigError(c.keyPath("friction_threshold_v"),
                        "must lie in (0, saturation_v = " + fmt(sat) + ") V, found " + fmt(v));
    cs.frictionThresholdV = v;
  }
  if (c.has("predictor_model")) {
    const std::string v = c.choice("predictor_model", {"linear", "friction_threshold", "encoder_aided"});
    cs.predictorModel = v == "friction_threshold" ? PredictorVariant::FrictionThreshold
                        : v == "encoder_aided"    ? PredictorVariant::EncoderAided
                                                  : PredictorVariant::Linear;
  }
  return cs;
}

SafetySection decodeSafety(const JsonFields& root) {
  SafetySection s;
  const JsonFields f = root.object("safety", true);
  s.followingErrorUm = optIn(f, "following_error_um", 0, 1e6);
  s.visionLossS = optIn(f, "vision_loss_s", 0, 3600);
  s.visionLossUm = optIn(f, "vision_loss_um", 0, 1e6);
  s.visionEncoderUm = optIn(f, "vision_encoder_um", 0, 1e6);
  s.travelXUm = optPositive(f, "travel_x_um", 1e6);
  s.travelYUm = optPositive(f, "travel_y_um", 1e6);
  s.maxSpeedUmS = optPositive(f, "max_speed_um_s", 1e6);
  s.maxAccelUmS2 = optPositive(f, "max_accel_um_s2", 1e9);
  return s;
}

// ---- encoding -------------------------------------------------------------------------------------

// Sets doc[path...] to `v` (creating objects on the way), or erases it when `v` is null.
void assign(json& doc, std::initializer_list<const char*> path, const json& v) {
  json* node = &doc;
  const auto last = std::prev(path.end());
  for (auto it = path.begin(); it != last; ++it) {
    if (!node->contains(*it) || !(*node)[*it].is_object()) {
      if (v.is_null()) return;  // nothing to erase
      (*node)[*it] = json::object();
    }
    node = &(*node)[*it];
  }
  if (v.is_null())
    node->erase(*last);
  else
    (*node)[*last] = v;
}
template <typename T>
json orNull(const std::optional<T>& v) {
  return v ? json(*v) : json();
}

const char* variantName(PredictorVariant v) {
  switch (v) {
    case PredictorVariant::FrictionThreshold:
      return "friction_threshold";
    case PredictorVariant::EncoderAided:
      return "encoder_aided";
    case PredictorVariant::Linear:
      break;
  }
  return "linear";
}

void encodeRunSections(const Setup& s, json& doc) {
  for (int a = 0; a < 2; ++a) {
    const auto& m = s.stage.arx[a];
    assign(doc, {"stage", kAxisKeys[a], "arx"},
           m ? json{{"a1", m->a1}, {"a2", m->a2}, {"b0", m->b0}, {"dt_s", m->dtS}} : json());
  }
  if (const auto& e = s.stage.geometricErrors) {
    assign(doc, {"stage", "geometric_errors"},
           json{{"pitch_amplitude_x_um", e->pitchAmplitudeXUm},
                {"pitch_amplitude_y_um", e->pitchAmplitudeYUm},
                {"pitch_period_um", e->pitchPeriodUm},
                {"pitch_phase_rad", e->pitchPhaseRad},
                {"cumulative_x_ppm", e->cumulativeXPpm},
                {"cumulative_y_ppm", e->cumulativeYPpm},
                {"squareness_rad", e->squarenessRad},
                {"thermal_drift_x_um", e->thermalDriftXUm},
                {"thermal_drift_y_um", e->thermalDriftYUm},
                {"thermal_time_constant_s", e->thermalTimeConstantS}});
  } else {
    assign(doc, {"stage", "geometric_errors"}, json());
  }
  assign(doc, {"stage", "encoder_counts_per_rev"}, orNull(s.stage.encoderCountsPerRev));

  const ControllerSection& c = s.controller;
  assign(doc, {"controller", "saturation_v"}, orNull(c.saturationV));
  assign(doc, {"controller", "encoder_aided_model"}, orNull(c.encoderAidedModel));
  assign(doc, {"controller", "friction_threshold_v"}, orNull(c.frictionThresholdV));
  assign(doc, {"controller", "predictor_model"}, c.predictorModel ? json(variantName(*c.predictorModel)) : json());
  for (int a = 0; a < 3; ++a) {
    const AxisGainsSection& g = c.axis[a];
    const char* k = kAxisKeys[a];
    assign(doc, {"controller", k, "kp"}, orNull(g.kp));
    assign(doc, {"controller", k, "ti_s"}, orNull(g.tiS));
    assign(doc, {"controller", k, "td_s"}, orNull(g.tdS));
    assign(doc, {"controller", k, "derivative_filter_s"}, orNull(g.derivativeFilterS));
    assign(doc, {"controller", k, "integral_reset_um"}, orNull(g.integralResetUm));
    assign(doc, {"controller", k, "lead_s"}, orNull(g.leadS));
    assign(doc, {"controller", k, "lag_s"}, orNull(g.lagS));
    assign(doc, {"controller", k, "velocity_feedforward"}, orNull(g.velocityFeedforward));
  }

  const SafetySection& f = s.safety;
  assign(doc, {"safety", "following_error_um"}, orNull(f.followingErrorUm));
  assign(doc, {"safety", "vision_loss_s"}, orNull(f.visionLossS));
  assign(doc, {"safety", "vision_loss_um"}, orNull(f.visionLossUm));
  assign(doc, {"safety", "vision_encoder_um"}, orNull(f.visionEncoderUm));
  assign(doc, {"safety", "travel_x_um"}, orNull(f.travelXUm));
  assign(doc, {"safety", "travel_y_um"}, orNull(f.travelYUm));
  assign(doc, {"safety", "max_speed_um_s"}, orNull(f.maxSpeedUmS));
  assign(doc, {"safety", "max_accel_um_s2"}, orNull(f.maxAccelUmS2));
}

void encodeOptical(const Setup& s, json& doc) {
  assign(doc, {"camera", "width"}, s.camera.width);
  assign(doc, {"camera", "height"}, s.camera.height);
  assign(doc, {"camera", "pixel_um"}, s.camera.pixelUm);
  assign(doc, {"camera", "mirror"}, s.camera.mirror ? json(true) : json());
  assign(doc, {"lcd", "pitch_h_um"}, s.lcd.pitchHUm);
  assign(doc, {"lcd", "pitch_v_um"}, s.lcd.pitchVUm);
  assign(doc, {"lcd", "subpixel_order"}, toString(s.lcd.order));
  assign(doc, {"lcd", "stripe_fill"}, s.lcd.stripeFill);
  assign(doc, {"lcd", "row_fill"}, s.lcd.rowFill);
  assign(doc, {"lcd", "columns"}, s.lcd.columns);
  assign(doc, {"lcd", "rows"}, s.lcd.rows);
  assign(doc, {"optics", "inv_magnification"}, s.camera.invMagnification);
  assign(doc, {"target", "pattern"}, toString(s.target.pattern));
  assign(doc, {"target", "polarity"}, toString(s.target.polarity));
  json refs = json::array();
  for (const auto& r : s.target.referenceElements) refs.push_back({r[0], r[1]});
  assign(doc, {"target", "reference_elements"}, refs);
  const OffsetCodeLayout& c = s.target.offsetCode;
  if (!(c == OffsetCodeLayout{}) || doc["target"].contains("offset_code")) {
    assign(doc, {"target", "offset_code"},
           json{{"enabled", c.enabled},
                {"x_start_dx", c.xStartDx},
                {"x_start_dy", c.xStartDy},
                {"y_start_dx", c.yStartDx},
                {"y_start_dy", c.yStartDy},
                {"x_word_bits", c.xWordBits},
                {"y_word_bits", c.yWordBits},
                {"step_um", c.stepUm},
                {"intensity", c.intensity}});
  }
}

// The hardware and calibrations sections are written from the typed values only when these differ
// from what the document holds, so that their JSON (a device index given as a number, extra keys
// in a record) stays as written.
void encodeHardware(const HardwareConfig& h, json& doc) {
  if (h == hardwareConfig(doc)) return;
  const CameraEntry camera = cameraEntry(h.camera);
  assign(doc, {"hardware", "camera"}, camera.camera);
  for (const std::string& key : cameraOptionKeys())
    assign(doc, {"hardware", "camera_options", key.c_str()},
           camera.options.is_object() ? camera.options.value(key, json()) : json());
  if (doc.contains("hardware") && doc["hardware"].is_object() && doc["hardware"].contains("camera_options") &&
      doc["hardware"]["camera_options"].is_object() && doc["hardware"]["camera_options"].empty())
    doc["hardware"].erase("camera_options");
  assign(doc, {"hardware", "camera_exposure_s"}, h.cameraExposureS > 0 ? json(h.cameraExposureS) : json());
  assign(doc, {"hardware", "stage"}, h.stage.empty() ? json() : json(h.stage));
}

void encodeCalibrations(const ProfileCalibrations& c, json& doc) {
  if (c == profileCalibrations(doc)) return;
  json history = json::array();
  for (const auto& r : c.history) history.push_back(toJson(r));
  json active = json::object();
  for (const auto& [kind, id] : c.active) active[kind] = id;
  doc["calibrations"] = {{"active", active}, {"history", history}};
}

}  // namespace

Setup ProfileCodec::decodeOrThrow(json doc, ProfileMigration* migration) {
  const ProfileMigration m = migrateProfile(doc);
  if (migration) *migration = m;
  const JsonFields root(doc, "");
  Setup s;
  decodeOptical(root, s);
  s.stage = decodeStage(root);
  s.controller = decodeController(root);
  s.safety = decodeSafety(root);
  s.hardware = hardwareConfig(doc);
  s.calibrations = profileCalibrations(doc);
  s.document = std::move(doc);
  return s;
}

Result<Setup> ProfileCodec::decode(const json& doc) {
  try {
    return decodeOrThrow(doc);
  } catch (const ConfigError& e) {
    return Result<Setup>::fail(IoErrc::BadProfile, e.what());
  }
}

json ProfileCodec::encode(const Setup& s) {
  json doc = s.document.is_object() ? s.document : json::object();
  doc["schema_version"] = kProfileSchemaVersion;
  encodeOptical(s, doc);
  encodeRunSections(s, doc);
  encodeHardware(s.hardware, doc);
  encodeCalibrations(s.calibrations, doc);
  return doc;
}

json ProfileCodec::parseText(std::string_view text, const std::string& file) { return parseJsonText(text, file); }

Setup ProfileCodec::load(const std::filesystem::path& file, ProfileMigration* migration) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw ConfigError("", "is a directory, not a profile", name);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError("", "cannot open profile", name);
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes) throw ConfigError("", "larger than 64 MiB: not a profile", name);
  }
  if (in.bad()) throw ConfigError("", "read error", name);
  try {
    return decodeOrThrow(parseText(text, name), migration);
  } catch (const ConfigError& e) {
    if (!e.file().empty()) throw;
    throw e.inFile(name);
  }
}

}  // namespace mtp
