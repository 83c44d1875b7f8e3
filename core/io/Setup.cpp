#include "mtp/io/Setup.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/JsonFields.h"

namespace mtp {
namespace {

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
  auto cell = [&](const char* key, int fallback) {
    if (!o.has(key)) return fallback;
    const int v = o.integer(key);
    if (v < -64 || v > 64)
      throw ConfigError(o.keyPath(key), "expected a whole number of LCD pixels in [-64, 64], got " + std::to_string(v));
    return v;
  };
  auto bits = [&](const char* key, int fallback) {
    if (!o.has(key)) return fallback;
    const int v = o.integer(key);
    if (v < 1 || v > 16) throw ConfigError(o.keyPath(key), "expected 1 to 16 word bits, got " + std::to_string(v));
    return v;
  };
  c.enabled = o.boolean("enabled", c.enabled);
  c.xStartDx = cell("x_start_dx", c.xStartDx);
  c.xStartDy = cell("x_start_dy", c.xStartDy);
  c.yStartDx = cell("y_start_dx", c.yStartDx);
  c.yStartDy = cell("y_start_dy", c.yStartDy);
  c.xWordBits = bits("x_word_bits", c.xWordBits);
  c.yWordBits = bits("y_word_bits", c.yWordBits);
  c.stepUm = o.positive("step_um", c.stepUm);
  if (c.stepUm >= lcd.stripePitchUm() || c.stepUm >= lcd.pitchVUm)
    throw ConfigError(o.keyPath("step_um"),
                      "must be smaller than the stripe pitch (H/3) and the row pitch V, so "
                      "that at least one code exists per axis");
  if (o.has("intensity")) {
    const int v = o.integer("intensity");
    if (v < 0 || v > 255) throw ConfigError(o.keyPath("intensity"), "expected a level 0-255, got " + std::to_string(v));
    c.intensity = v;
  }
  return c;
}

}  // namespace

Setup parseSetup(const nlohmann::json& doc) {
  const JsonFields root(doc, "");
  Setup s;
  s.document = doc;

  const JsonFields cam = root.object("camera");
  s.camera.width = cam.positiveInt("width");
  s.camera.height = cam.positiveInt("height");
  s.camera.pixelUm = cam.positive("pixel_um");
  s.camera.mirror = cam.boolean("mirror", false);
  if (s.camera.width > 20000 || s.camera.height > 20000)
    throw ConfigError(cam.keyPath(s.camera.width > 20000 ? "width" : "height"), "larger than 20000 px");

  const JsonFields lcd = root.object("lcd");
  s.lcd.pitchHUm = lcd.positive("pitch_h_um");
  s.lcd.pitchVUm = lcd.positive("pitch_v_um");
  s.lcd.order = lcd.choice("subpixel_order", {"RGB", "BGR"}) == "RGB" ? SubpixelOrder::RGB : SubpixelOrder::BGR;
  s.lcd.stripeFill = lcd.inRange("stripe_fill", 0.05, 1.0, s.lcd.stripeFill);
  s.lcd.rowFill = lcd.inRange("row_fill", 0.05, 1.0, s.lcd.rowFill);
  s.lcd.columns = lcd.positiveInt("columns", s.lcd.columns);
  s.lcd.rows = lcd.positiveInt("rows", s.lcd.rows);

  const JsonFields optics = root.object("optics");
  s.camera.invMagnification = optics.positive("inv_magnification");

  const JsonFields target = root.object("target");
  s.target.pattern = target.choice("pattern", {"crosshair", "checker"}) == "crosshair" ? TargetPattern::Crosshair
                                                                                       : TargetPattern::Checker;
  s.target.polarity =
      target.choice("polarity", {"white_on_black", "black_on_white"}, "white_on_black") == "white_on_black"
          ? TargetPolarity::WhiteOnBlack
          : TargetPolarity::BlackOnWhite;
  s.target.referenceElements.clear();
  if (target.has("reference_elements")) {
    const auto& refs = target.raw("reference_elements");
    const std::string key = target.keyPath("reference_elements");
    if (!refs.is_array()) throw ConfigError(key, std::string("expected an array, found ") + refs.type_name());
    for (std::size_t i = 0; i < refs.size(); ++i) {
      const auto& e = refs[i];
      const std::string ekey = key + "[" + std::to_string(i) + "]";
      if (!e.is_array() || e.size() != 2 || !e[0].is_number_integer() || !e[1].is_number_integer())
        throw ConfigError(ekey, "expected [dx, dy] in whole LCD pixels");
      s.target.referenceElements.push_back({e[0].get<int>(), e[1].get<int>()});
    }
    if (!s.target.referenceElements.empty() && s.target.referenceElements.size() != 4)
      throw ConfigError(
          key, "expected 4 reference elements (or none), found " + std::to_string(s.target.referenceElements.size()));
  } else if (s.target.pattern == TargetPattern::Crosshair) {
    s.target.referenceElements = TargetLayout{}.referenceElements;
  }
  s.target.offsetCode = readOffsetCode(target, s.lcd);
  return s;
}

Setup loadSetup(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError("", "cannot open setup file '" + file.string() + "'");
  nlohmann::json doc = parseJsonDepthLimited(in, file.string());  // nesting limited before any recursion
  return parseSetup(doc);
}

nlohmann::json toJson(const Setup& s) {
  nlohmann::json doc = s.document.is_object() ? s.document : nlohmann::json::object();
  doc["camera"]["width"] = s.camera.width;
  doc["camera"]["height"] = s.camera.height;
  doc["camera"]["pixel_um"] = s.camera.pixelUm;
  if (s.camera.mirror) doc["camera"]["mirror"] = true;
  doc["lcd"]["pitch_h_um"] = s.lcd.pitchHUm;
  doc["lcd"]["pitch_v_um"] = s.lcd.pitchVUm;
  doc["lcd"]["subpixel_order"] = toString(s.lcd.order);
  doc["lcd"]["stripe_fill"] = s.lcd.stripeFill;
  doc["lcd"]["row_fill"] = s.lcd.rowFill;
  doc["lcd"]["columns"] = s.lcd.columns;
  doc["lcd"]["rows"] = s.lcd.rows;
  doc["optics"]["inv_magnification"] = s.camera.invMagnification;
  doc["target"]["pattern"] = toString(s.target.pattern);
  doc["target"]["polarity"] = toString(s.target.polarity);
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& r : s.target.referenceElements) refs.push_back({r[0], r[1]});
  doc["target"]["reference_elements"] = refs;
  const OffsetCodeLayout& c = s.target.offsetCode;
  if (!(c == OffsetCodeLayout{}) || doc["target"].contains("offset_code")) {
    doc["target"]["offset_code"] = {
        {"enabled", c.enabled},       {"x_start_dx", c.xStartDx}, {"x_start_dy", c.xStartDy},
        {"y_start_dx", c.yStartDx},   {"y_start_dy", c.yStartDy}, {"x_word_bits", c.xWordBits},
        {"y_word_bits", c.yWordBits}, {"step_um", c.stepUm},      {"intensity", c.intensity}};
  }
  return doc;
}

Setup defaultSetup() {
  Setup s;
  s.document = toJson(s);
  return s;
}

}  // namespace mtp
