// CLI11 wiring of spacetrace's bench subcommands: `bench [--json] [--quick] [--meshing-1m]
// [--no-opencl] [--markdown F] [--json-file F]` and `bench fidelity [--rays N] [--seed S] [--quick]
// [--no-opencl] [--json] [--space NAME]... [--uniform LIST] [--tolerance LIST] [--no-uniform]
// [--no-tolerance] [--markdown F] [--json-file F]`.
#pragma once

#include <CLI/CLI.hpp>

#include "spacemesh/bench/bench_cli.h"

namespace spacemesh::app {

struct BenchApps {
  CLI::App* bench = nullptr;
  CLI::App* fidelity = nullptr;
};

inline BenchApps add_bench_subcommands(CLI::App& parent, bench::BenchCommand& bench_command,
                                       bench::FidelityCommand& fidelity_command) {
  BenchApps apps;
  apps.bench = parent.add_subcommand(
      "bench", "Speed benchmark: tracing, memory, meshing, one run with its baselines");
  apps.bench->add_flag("--json", bench_command.json, "print one JSON object");
  apps.bench->add_flag("--quick", bench_command.quick, "small meshes and ray counts (smoke test)");
  apps.bench->add_flag("--meshing-1m", bench_command.meshing_1m,
                       "also mesh ~1M tets (slow on 2 cores)");
  apps.bench->add_flag("!--no-opencl", bench_command.opencl, "skip OpenCL");
  apps.bench->add_option("--markdown", bench_command.markdown,
                         "update the generated part of this file");
  apps.bench->add_option("--json-file", bench_command.json_file, "also write the JSON here");
  apps.fidelity = apps.bench->add_subcommand(
      "fidelity", "Convergence of the mesh tracer against exact geodesics (black hole, hypercone)");
  apps.fidelity->add_option("--rays", fidelity_command.rays, "rays per space")
      ->capture_default_str();
  apps.fidelity->add_option("--seed", fidelity_command.seed, "ray seed")->capture_default_str();
  apps.fidelity->add_flag("--quick", fidelity_command.quick, "coarse series only");
  apps.fidelity->add_flag("!--no-opencl", fidelity_command.opencl, "skip OpenCL");
  apps.fidelity->add_flag("--json", fidelity_command.json, "print the JSON instead of the table");
  apps.fidelity->add_option("--space", fidelity_command.spaces, "only these spaces (repeatable)");
  apps.fidelity
      ->add_option("--uniform", fidelity_command.uniform, "max_edge series for every space")
      ->delimiter(',');
  apps.fidelity
      ->add_option("--tolerance", fidelity_command.tolerance, "tolerance series for every space")
      ->delimiter(',');
  apps.fidelity->add_flag("--no-uniform", fidelity_command.skip_uniform, "no uniform series");
  apps.fidelity->add_flag("--no-tolerance", fidelity_command.skip_tolerance, "no tolerance series");
  apps.fidelity->add_flag("!--no-models", fidelity_command.models,
                          "flat geodesics with the affine launch only (no smooth engines)");
  apps.fidelity
      ->add_option("--picture-width", fidelity_command.picture_width,
                   "picture row width (0: no picture row)")
      ->capture_default_str();
  apps.fidelity
      ->add_option("--picture-height", fidelity_command.picture_height, "picture row height")
      ->capture_default_str();
  apps.fidelity
      ->add_option("--markdown", fidelity_command.markdown, "markdown file to update ('' = none)")
      ->capture_default_str();
  apps.fidelity->add_option("--json-file", fidelity_command.json_file, "JSON copy ('' = none)")
      ->capture_default_str();
  return apps;
}

}  // namespace spacemesh::app
