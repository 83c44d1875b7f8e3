// `mtp render --setup SETUP.json --pose POSE.json --out FRAME.png`: renders one synthetic camera
// frame of the target (SyntheticCamera) and writes FRAME.png plus FRAME.json with the ground truth.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/io/ConfigError.h"
#include "mtp/io/JsonDepthLimit.h"
#include "mtp/io/JsonFields.h"
#include "mtp/optics/SyntheticCamera.h"
#include "mtp/target/TargetRasterizer.h"

namespace mtp::cli {
namespace {

constexpr const char* kPoseHelp = R"(POSE.json keys (all optional unless marked; names as in the data set's "params"):
  stripe_index (required)  vertical line = absolute stripe from the LCD's left edge (column = div 3,
                           stripe = mod 3); checker: the corner lies on that stripe's left edge
  row_index (required)     horizontal line = that LCD row; checker: the corner lies on its top edge
  pattern                  "crosshair" | "checker" | "grid" (default: the setup's target.pattern)
  theta_rad                angle of the LCD +X axis in the image, from +u towards +v (0)
  offset_u_px, offset_v_px reference point lands at image centre + offset (0, 0)
  camera_T_um              [x, y]: instead of the offsets, fix the camera: this LCD point (um)
                           lands on the image centre (a still camera, target moved on the LCD)
  seed                     temporal noise seed (0); same seed, same frame
  polarity                 "white_on_black" | "black_on_white" (setup's)
  ref_elements             draw the setup's reference dots (true)
  line_intensity, dot_intensity, background_intensity   LCD levels 0-255 (255, 255, 0)
  code_offset_x_um, code_offset_y_um   draw the embedded offset code (chapter 6) carrying them
  supersample (4)          S x S samples per CCD pixel (area integration)
  psf_sigma_px (0.8)       Gaussian optics blur
  blur_grid (1)            apply the blur on a K x finer grid before pixel integration (1..supersample;
                           2 or supersample cut a narrow line's sub-pixel centroid bias, cost more)
  gain_dn (400)            DN of a pixel fully covered by a lit aperture of weight 1
  black_dn (5), read_noise_dn (3), shot_dn_per_e (0.25: shot variance = this x signal DN)
  stripe_weights ([0.85, 1.0, 0.7])  monochrome response x brightness of R, G, B
  black_leak (0.003)       emission of dark LCD areas, fraction of a lit aperture
  vignetting (0.1)         fall-off at the image corner: 1 - v r^2 / r_corner^2
  prnu (0.005), prnu_seed (1)   sensor gain non-uniformity sigma and its fixed-pattern seed
  lcd_mura (0.02), mura_seed (1)  LCD stripe brightness non-uniformity sigma and seed
  noiseless (false)        no read/shot noise, PRNU, mura or vignetting
  overrides of the setup: image_w, image_h, ccd_pixel_um, inv_magnification, lcd_pitch_h_um,
  lcd_pitch_v_um, stripe_fill, row_fill, mirror
FRAME.json: x_px, y_px, theta_rad (ground truth, DESIGN.md conventions), pattern, camera_T_um,
lcd_um_per_ccd_px, inv_magnification, code (if drawn) and params (everything used).)";

std::uint64_t readSeed(const JsonFields& f, const std::string& key, std::uint64_t fallback) {
  if (!f.has(key)) return fallback;
  const nlohmann::json& j = f.raw(key);
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
  throw ConfigError(f.keyPath(key), "expected a non-negative integer seed");
}

nlohmann::json loadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("", "cannot open pose file '" + path + "'");
  return parseJsonDepthLimited(in, path);
}

Runner setup(CLI::App& sub) {
  auto setupPath = std::make_shared<std::string>();
  auto posePath = std::make_shared<std::string>();
  auto outPath = std::make_shared<std::string>();
  sub.add_option("--setup", *setupPath, "setup/profile JSON (default: the built-in default setup)");
  sub.add_option("--pose", *posePath, "POSE.json: target placement, pose and photometry (see below)")->required();
  sub.add_option("--out", *outPath, "FRAME.png to write; FRAME.json (ground truth) is written beside it")->required();
  sub.footer(kPoseHelp);
  return [setupPath, posePath, outPath] {
    Setup s = setupOrDefault(*setupPath);
    const nlohmann::json doc = loadJson(*posePath);
    const JsonFields p(doc, "");

    CameraModel cam = s.camera;
    cam.width = p.positiveInt("image_w", cam.width);
    cam.height = p.positiveInt("image_h", cam.height);
    if (cam.width > 20000 || cam.height > 20000) throw ConfigError("image_w", "larger than 20000 px");
    cam.pixelUm = p.positive("ccd_pixel_um", cam.pixelUm);
    cam.invMagnification = p.positive("inv_magnification", cam.invMagnification);
    cam.mirror = p.boolean("mirror", cam.mirror);
    LcdGeometry lcd = s.lcd;
    lcd.pitchHUm = p.positive("lcd_pitch_h_um", lcd.pitchHUm);
    lcd.pitchVUm = p.positive("lcd_pitch_v_um", lcd.pitchVUm);
    lcd.stripeFill = p.inRange("stripe_fill", 0.05, 1.0, lcd.stripeFill);
    lcd.rowFill = p.inRange("row_fill", 0.05, 1.0, lcd.rowFill);

    TargetShot shot;
    shot.layout = s.target;
    const std::string pattern = p.choice("pattern", {"crosshair", "checker", "grid"}, toString(s.target.pattern));
    shot.layout.pattern = *targetPatternFromName(pattern);
    const std::string pol = p.choice("polarity", {"white_on_black", "black_on_white"}, toString(s.target.polarity));
    shot.layout.polarity = pol == "white_on_black" ? TargetPolarity::WhiteOnBlack : TargetPolarity::BlackOnWhite;
    if (!p.boolean("ref_elements", true)) shot.layout.referenceElements.clear();
    shot.layout.lineIntensity = static_cast<int>(p.inRange("line_intensity", 0, 255, shot.layout.lineIntensity));
    shot.layout.dotIntensity = static_cast<int>(p.inRange("dot_intensity", 0, 255, shot.layout.dotIntensity));
    shot.layout.backgroundIntensity =
        static_cast<int>(p.inRange("background_intensity", 0, 255, shot.layout.backgroundIntensity));
    shot.placement.stripeIndex = p.integer("stripe_index");
    shot.placement.rowIndex = p.integer("row_index");
    if (p.has("code_offset_x_um") || p.has("code_offset_y_um")) {
      shot.layout.offsetCode.enabled = true;
      shot.placement.codeOffsetXUm = p.number("code_offset_x_um", 0.0);
      shot.placement.codeOffsetYUm = p.number("code_offset_y_um", 0.0);
    }
    shot.thetaRad = p.number("theta_rad", 0.0);
    shot.offsetUPx = p.number("offset_u_px", 0.0);
    shot.offsetVPx = p.number("offset_v_px", 0.0);
    const std::uint64_t seed = readSeed(p, "seed", 0);

    RenderSettings rs = p.boolean("noiseless", false) ? RenderSettings::noiseless() : RenderSettings{};
    rs.supersample = static_cast<int>(p.inRange("supersample", 1, 16, rs.supersample));
    rs.psfSigmaPx = p.inRange("psf_sigma_px", 0, 50, rs.psfSigmaPx);
    rs.blurGrid = static_cast<int>(p.inRange("blur_grid", 1, 16, rs.blurGrid));
    rs.gainDn = p.inRange("gain_dn", 0, 1e6, rs.gainDn);
    rs.blackDn = p.inRange("black_dn", -255, 255, rs.blackDn);
    rs.readNoiseDn = p.inRange("read_noise_dn", 0, 255, rs.readNoiseDn);
    rs.shotDnPerE = p.inRange("shot_dn_per_e", 0, 255, rs.shotDnPerE);
    rs.blackLeak = p.inRange("black_leak", 0, 1, rs.blackLeak);
    rs.vignetting = p.inRange("vignetting", 0, 1, rs.vignetting);
    rs.prnu = p.inRange("prnu", 0, 0.99, rs.prnu);
    rs.prnuSeed = readSeed(p, "prnu_seed", rs.prnuSeed);
    rs.lcdMura = p.inRange("lcd_mura", 0, 0.99, rs.lcdMura);
    rs.muraSeed = readSeed(p, "mura_seed", rs.muraSeed);
    if (p.has("stripe_weights")) {
      const nlohmann::json& w = p.raw("stripe_weights");
      if (!w.is_array() || w.size() != 3 || !w[0].is_number() || !w[1].is_number() || !w[2].is_number() ||
          w[0].get<double>() < 0 || w[1].get<double>() < 0 || w[2].get<double>() < 0)
        throw ConfigError("stripe_weights", "expected [r, g, b], three non-negative numbers");
      for (int k = 0; k < 3; ++k) rs.stripeWeights[k] = w[k].get<double>();
    }

    Result<LcdImage> image = rasterizeTarget(lcd, shot.layout, shot.placement);
    if (!image) throw ConfigError("", image.error().message);
    SyntheticCamera camera(cam, rs);
    CameraPose pose = SyntheticCamera::shotPose(cam, lcd, shot);
    if (p.has("camera_T_um")) {
      const nlohmann::json& t = p.raw("camera_T_um");
      if (!t.is_array() || t.size() != 2 || !t[0].is_number() || !t[1].is_number())
        throw ConfigError("camera_T_um", "expected [x_um, y_um], two numbers");
      pose = CameraPose{shot.thetaRad, t[0].get<double>(), t[1].get<double>()};
    }
    Result<RenderedFrame> frame = camera.render(*image, pose, seed);
    if (!frame) throw ConfigError("", frame.error().message);

    const std::filesystem::path png(*outPath);
    std::filesystem::path json = png;
    json.replace_extension(".json");
    std::string ext = png.extension().string();
    for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (ext != ".png" && ext != ".pgm" && ext != ".bmp" && ext != ".tif" && ext != ".tiff")
      throw UsageError("--out must name a .png, .pgm, .bmp or .tif file, got '" + png.string() + "'");
    for (const std::string* in : {posePath.get(), setupPath.get()}) {
      std::error_code ec;
      if (!in->empty() && std::filesystem::equivalent(json, *in, ec))
        throw UsageError("the ground truth '" + json.string() + "' would overwrite the input '" + *in + "'");
    }
    bool written = false;
    try {
      written = cv::imwrite(png.string(), frame->gray);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("cannot write '" + png.string() + "': " + e.what());
    }
    if (!written) throw std::runtime_error("cannot write '" + png.string() + "'");

    nlohmann::json params = doc;
    params["image_w"] = cam.width, params["image_h"] = cam.height, params["ccd_pixel_um"] = cam.pixelUm;
    params["inv_magnification"] = cam.invMagnification, params["lcd_pitch_h_um"] = lcd.pitchHUm;
    params["lcd_pitch_v_um"] = lcd.pitchVUm, params["stripe_fill"] = lcd.stripeFill, params["row_fill"] = lcd.rowFill;
    params["stripe_weights"] = rs.stripeWeights, params["black_leak"] = rs.blackLeak;
    params["psf_sigma_px"] = rs.psfSigmaPx, params["gain_dn"] = rs.gainDn, params["black_dn"] = rs.blackDn;
    params["read_noise_dn"] = rs.readNoiseDn, params["shot_dn_per_e"] = rs.shotDnPerE;
    params["supersample"] = rs.supersample, params["blur_grid"] = rs.blurGrid, params["pattern"] = pattern,
    params["polarity"] = pol;
    params["stripe_index"] = shot.placement.stripeIndex, params["row_index"] = shot.placement.rowIndex;
    params["theta_rad"] = shot.thetaRad, params["offset_u_px"] = shot.offsetUPx, params["offset_v_px"] = shot.offsetVPx;
    params["ref_elements"] = !shot.layout.referenceElements.empty(), params["seed"] = seed;
    params["vignetting"] = rs.vignetting, params["prnu"] = rs.prnu, params["prnu_seed"] = rs.prnuSeed;
    params["lcd_mura"] = rs.lcdMura, params["mura_seed"] = rs.muraSeed;
    nlohmann::json truth = {{"pattern", pattern},
                            {"x_px", frame->xPx},
                            {"y_px", frame->yPx},
                            {"theta_rad", frame->thetaRad},
                            {"lcd_um_per_ccd_px", cam.umPerPx()},
                            {"inv_magnification", cam.invMagnification},
                            {"camera_T_um", {frame->pose.tXUm, frame->pose.tYUm}},
                            {"params", params}};
    if (shot.layout.offsetCode.enabled) {
      const Result<OffsetCodeWord> w =
          encodeOffset(shot.placement.codeOffsetXUm, shot.placement.codeOffsetYUm, lcd, shot.layout.offsetCode);
      if (w) truth["code"] = {{"x_code", w->xCode}, {"y_code", w->yCode}, {"x_um", w->xUm}, {"y_um", w->yUm}};
    }
    std::ofstream out(json);
    out << truth.dump(1) << '\n';
    if (!out) throw std::runtime_error("cannot write '" + json.string() + "'");
    printJsonLine({{"ok", true},
                   {"frame", png.string()},
                   {"truth", json.string()},
                   {"x_px", frame->xPx},
                   {"y_px", frame->yPx},
                   {"theta_rad", frame->thetaRad}});
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"render", "Render a synthetic camera frame of the target and its ground truth", &setup});

}  // namespace
}  // namespace mtp::cli
