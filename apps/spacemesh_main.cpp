// spacemesh: generate, check and summarise space-meshes. The options and the subcommands live in
// the app library (spacemesh/app/spacemesh_cli.h).
#include <iostream>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/spacemesh_cli.h"

int main(int argc, char** argv) {
  using namespace spacemesh::app;
  CLI::App app;
  SpacemeshCommands commands;
  const SpacemeshApps apps = add_spacemesh_options(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_with_exit_code(
      "spacemesh",
      [&] { return run_spacemesh(app, apps, commands, argc, argv, std::cout, std::cerr); },
      std::cerr);
}
