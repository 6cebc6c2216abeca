// spacetrace's command line: its subcommands and options (CLI11), and the call each one makes.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>

#include "spacemesh/app/bench_options.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/bench/bench_cli.h"

namespace spacemesh::app {

struct SpacetraceCommands {
  RenderCommand render;
  RayCommand ray;
  PathCommand path;
  bench::BenchCommand bench;
  bench::FidelityCommand fidelity;
};

struct SpacetraceApps {
  CLI::App* render = nullptr;
  CLI::App* ray = nullptr;
  CLI::App* path = nullptr;
  BenchApps bench;
};

// Declares the subcommands on `app`, writing what is given into `commands`.
SpacetraceApps add_spacetrace_options(CLI::App& app, SpacetraceCommands& commands);

// Runs the parsed subcommand; returns its exit code, throws Error like the calls it makes.
int run_spacetrace(const SpacetraceApps& apps, const SpacetraceCommands& commands,
                   std::ostream& out, std::ostream& log);

}  // namespace spacemesh::app
