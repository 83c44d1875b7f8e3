// `mtp run-info RUN.mtprun`: prints the run at a glance as one JSON object (status, samples,
// frames, start, stop, path, protocol, uuid, …). Reads the file strictly read-only.
#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/io/RunFileReader.h"

namespace mtp::cli {
namespace {

Runner setup(CLI::App& sub) {
  auto file = std::make_shared<std::string>();
  sub.add_option("RUN", *file, "run file (.mtprun)")->required();
  return [file] {
    auto reader = RunFileReader::open(*file);
    if (!reader.ok()) throw UsageError(reader.error().message);
    printJsonLine(toJson(reader->summary()));
    return 0;
  };
}

const bool kRegistered =
    registerCommand({"run-info", "Print a run file's status, counts and provenance as JSON", &setup});

}  // namespace
}  // namespace mtp::cli
