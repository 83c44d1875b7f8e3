#include "mtp/io/Setup.h"

#include <fstream>

#include "mtp/io/JsonFields.h"

namespace mtp {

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
  s.target.polarity = target.choice("polarity", {"white_on_black", "black_on_white"}, "white_on_black") ==
                              "white_on_black"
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
      throw ConfigError(key, "expected 4 reference elements (or none), found " +
                                 std::to_string(s.target.referenceElements.size()));
  } else if (s.target.pattern == TargetPattern::Crosshair) {
    s.target.referenceElements = TargetLayout{}.referenceElements;
  }
  return s;
}

Setup loadSetup(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError("", "cannot open setup file '" + file.string() + "'");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError("", "'" + file.string() + "' is not valid JSON: " + e.what());
  }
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
  return doc;
}

Setup defaultSetup() {
  Setup s;
  s.document = toJson(s);
  return s;
}

}  // namespace mtp
