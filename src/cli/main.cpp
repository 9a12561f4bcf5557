// SPDX-License-Identifier: MIT
// luxplan command line: maps subcommands to the libraries and exceptions to exit codes.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.h"
#include "flags.h"
#include "luxplan/core/error.h"
#include "luxplan/core/progress.h"
#include "luxplan/core/version.h"

int main(int argc, char** argv) {
  using namespace luxplan::cli;
  auto logger = spdlog::stderr_color_mt("luxplan");
  logger->set_pattern("%^%l%$: %v");
  spdlog::set_default_logger(logger);

  CLI::App app{"luxplan — lighting analysis and inverse lighting design for buildings"};
  app.set_version_flag("--version", std::string("luxplan ") + luxplan::version());
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success (analyze, design: every room meets its requirements); 1 internal "
      "error;\n"
      "2 bad input (the message names the file and the place; nothing is written); 3 analyze or "
      "design\n"
      "finished and wrote its outputs, but at least one room fails its requirements (for CI); 4 a "
      "read\n"
      "or a write failed (permission denied, disk full; nothing is written).\n"
      "All illuminances are maintained values in lx (computed x maintenance factor); lengths in "
      "m.");
  std::vector<std::function<int()>> commands = {addAnalyzeCommand(app),  addLuminaireCommand(app),
                                                addOperatorCommand(app), addDesignCommand(app),
                                                addInfoCommand(app),     addConvertCommand(app),
                                                addExportIfcCommand(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const auto& command : commands) {
      const int code = command();
      if (code >= 0) return code;
    }
    return kExitInternal;
  } catch (const luxplan::SettingError& e) {
    spdlog::error("{}: {}", flagOf(e.setting()), e.message());
    return kExitBadInput;
  } catch (const luxplan::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitIo;
  } catch (const luxplan::Error& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const luxplan::Cancelled&) {
    spdlog::error("cancelled");
    return kExitInternal;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return kExitInternal;
  }
}
