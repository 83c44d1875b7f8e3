// `mtp sysid --simulate [--friction on|off] [--seed N] [--amplitude V]`: the chirp identification of
// chapter 5 on the simulated default axis (encoder quantization included); one JSON object.
#include <cmath>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/sysid/SysidExperiment.h"

namespace mtp::cli {
namespace {

constexpr double kMinAmplitudeV = 0.1;

Runner setup(CLI::App& sub) {
  auto simulate = std::make_shared<bool>(false);
  auto friction = std::make_shared<std::string>("off");
  auto seed = std::make_shared<std::uint64_t>(1);
  auto amplitude = std::make_shared<double>(5.0);
  sub.add_flag("--simulate", *simulate, "identify the simulated default axis (required: no hardware driver here)");
  sub.add_option("--friction", *friction, "simulate friction: on|off (default off)");
  sub.add_option("--seed", *seed, "seed of the initial sub-count angle and the held-out validation signal")
      ->check(seedValidator());
  sub.add_option("--amplitude", *amplitude, "chirp amplitude, V in [0.1, 12.24] (default 5)");
  return [=] {
    if (!*simulate) throw UsageError("only --simulate is supported (identifying hardware needs a stage driver)");
    if (*friction != "on" && *friction != "off")
      throw UsageError("--friction must be 'on' or 'off', got '" + *friction + "'");
    // Below kMinAmplitudeV the chirp moves the axis by too few encoder counts for eq. 5.8's least
    // squares: the fitted b0 is noise (1e-300 V gave b0 = 2.3e291).
    if (!(*amplitude >= kMinAmplitudeV && *amplitude <= kDriveSaturationV))
      throw UsageError(
          "--amplitude must be in [0.1, 12.24] V (the drive's range; below 0.1 V the encoder "
          "hardly sees the motion)");
    AxisPlantParams plant;
    plant.friction.enabled = *friction == "on";
    SysidExperimentOptions opt;
    opt.seed = *seed;
    opt.chirp.amplitudeV = *amplitude;
    const Result<SysidReport> r = runSysidExperiment(plant, opt);
    if (!r) {
      nlohmann::json err{{"ok", false}, {"error", r.error().name()}, {"message", r.error().message}};
      printJsonLine(err);
      return 1;
    }
    nlohmann::json out;
    out["a1"] = r->estimated.a1;
    out["a2"] = r->estimated.a2;
    out["b0"] = r->estimated.b0;
    out["fit_percent"] = r->fitPercent;
    out["estimation_fit_percent"] = r->estimationFitPercent;
    out["plant"] = {{"a1", r->plantArx.a1}, {"a2", r->plantArx.a2}, {"b0", r->plantArx.b0}};
    out["relative_error_percent"] = {{"a1", 100.0 * (r->estimated.a1 / r->plantArx.a1 - 1.0)},
                                     {"a2", 100.0 * (r->estimated.a2 / r->plantArx.a2 - 1.0)},
                                     {"b0", 100.0 * (r->estimated.b0 / r->plantArx.b0 - 1.0)}};
    out["dt_s"] = r->estimated.dtS;
    out["samples"] = r->samples;
    out["max_abs_angle_rad"] = r->maxAbsAngleRad;
    out["step_error"] = {{"max_abs_rad", r->stepError.maxAbsError},
                         {"final_abs_rad", r->stepError.finalAbsError},
                         {"final_growth_rad_per_s", r->stepError.finalGrowthPerS}};
    out["friction"] = *friction;
    out["seed"] = *seed;
    out["amplitude_v"] = *amplitude;
    printJsonLine(out);
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"sysid", "ARX(2,1) identification from the dissertation's chirp (simulated axis)", &setup});

}  // namespace
}  // namespace mtp::cli
