// `mtp check-setup SETUP.json`: validates a setup/profile with the same decoding as simulate,
// calibrate, stats and the workbench (io/ProfileCodec) and prints it as it would be written back.
#include "CliSupport.h"
#include "CommandRegistry.h"

namespace mtp::cli {
namespace {

Runner setup(CLI::App& sub) {
  auto file = std::make_shared<std::string>();
  sub.add_option("SETUP", *file, "setup or profile JSON")->required();
  return [file] {
    const Setup s = loadSetup(*file);
    nlohmann::json out = toJson(s);
    out["ok"] = true;
    out["lcd_um_per_ccd_px"] = s.camera.umPerPx();
    printJsonLine(out);
    return 0;
  };
}

const bool kRegistered = registerCommand({"check-setup", "Validate a setup/profile JSON and print it", &setup});

}  // namespace
}  // namespace mtp::cli
