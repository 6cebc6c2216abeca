// spacetrace: look from inside a space-mesh by tracing geodesics tet by tet. The options and the
// subcommands live in the app library (spacemesh/app/spacetrace_cli.h).
#include <iostream>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/spacetrace_cli.h"

int main(int argc, char** argv) {
  using namespace spacemesh::app;
  CLI::App app;
  SpacetraceCommands commands;
  const SpacetraceApps apps = add_spacetrace_options(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_with_exit_code(
      "spacetrace", [&] { return run_spacetrace(apps, commands, std::cout, std::cerr); },
      std::cerr);
}
