// spacemesh's command line: its subcommands and options (CLI11), and the call each one makes.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "spacemesh/app/mesh_commands.h"

namespace spacemesh::app {

struct SpacemeshCommands {
  GenerateCommand generate;
  std::map<std::string, double> shortcut_values;  // every --rs, --r-in, ... (given or not)
  std::string spec_file;
  std::string mesh;  // check and info
  bool json = false;
};

struct SpacemeshApps {
  CLI::App* generate = nullptr;
  CLI::App* check = nullptr;
  CLI::App* info = nullptr;
};

// Declares the subcommands on `app`, writing what is given into `commands`.
SpacemeshApps add_spacemesh_options(CLI::App& app, SpacemeshCommands& commands);

// Runs the subcommand `app` parsed from argc/argv; returns its exit code, throws Error like the
// calls it makes. With --spec FILE the file is read first and the command line applied again on
// top of it (CLI11 assigns only the options that were given, so every option overrides the file).
int run_spacemesh(CLI::App& app, const SpacemeshApps& apps, SpacemeshCommands& commands, int argc,
                  char** argv, std::ostream& out, std::ostream& log);

}  // namespace spacemesh::app
