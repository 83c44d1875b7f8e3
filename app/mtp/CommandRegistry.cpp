#include "CommandRegistry.h"

#include <algorithm>

namespace mtp::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
}  // namespace

bool registerCommand(Command command) {
  registry().push_back(std::move(command));
  std::sort(registry().begin(), registry().end(), [](const Command& a, const Command& b) { return a.name < b.name; });
  return true;
}

const std::vector<Command>& commands() { return registry(); }

}  // namespace mtp::cli
