// mtp: the MTP Workbench command-line tool. Subcommands register themselves (CommandRegistry.h).
#include <clocale>
#include <csignal>
#include <iostream>
#include <map>
#include <string>

#include "CliSupport.h"
#include "CommandRegistry.h"
#include "mtp/GitHash.h"
#include "mtp/io/ConfigError.h"

int main(int argc, char** argv) {
  std::setlocale(LC_ALL, "C");
  // A file-size limit (ulimit -f) makes write() fail with EFBIG, reported like a full disk,
  // instead of killing the process with a core dump.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"MTP Workbench command-line tool: render, estimate, simulate, identify and report."};
  app.set_version_flag("--version", std::string("mtp ") + MTP_VERSION + " (" + MTP_GIT_HASH + ")");
  app.require_subcommand(1);
  std::map<CLI::App*, mtp::cli::Runner> runners;
  for (const auto& c : mtp::cli::commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    runners[sub] = c.setup(*sub);
  }
  // The first word that is not an option names the command: an unknown one is an error, also
  // with --help (CLI11 would print the general help and exit 0).
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    bool known = false;
    std::string names;
    for (const auto& c : mtp::cli::commands()) {
      known = known || c.name == word;
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!known) {
      std::cerr << "mtp: unknown command '" << word << "' (commands: " << names << "; mtp --help)\n";
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  for (auto& [sub, run] : runners) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const mtp::ConfigError& e) {
      std::cerr << "mtp " << sub->get_name() << ": configuration error: " << e.what() << '\n';
      return 2;
    } catch (const mtp::cli::UsageError& e) {
      std::cerr << "mtp " << sub->get_name() << ": " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "mtp " << sub->get_name() << ": error: " << e.what() << '\n';
      return 1;
    }
  }
  return 2;
}
