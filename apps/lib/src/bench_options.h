// CLI11 wiring of spacetrace's bench subcommands: `bench [--json] [--quick] [--meshing-1m]
// [--no-opencl] [--markdown F] [--json-file F]` and `bench fidelity [--rays N] [--seed S] [--quick]
// [--no-opencl] [--json] [--space NAME]... [--uniform LIST] [--tolerance LIST] [--no-uniform]
// [--no-tolerance] [--markdown F] [--json-file F]`.
#pragma once

#include <CLI/CLI.hpp>

#include "spacemesh/app/options.h"
#include "spacemesh/bench/bench_cli.h"

namespace spacemesh::app {

struct BenchApps {
  CLI::App* bench = nullptr;
  CLI::App* fidelity = nullptr;
  CLI::App* figure = nullptr;
  CLI::App* closed_forms = nullptr;
};

// An X,Y,Z option parsed by parse_vec3 into `target`; its errors become CLI11 usage errors.
inline CLI::Option* add_vec3_option(CLI::App& app, const std::string& name,
                                    std::array<double, 3>& target, const std::string& help) {
  return app
      .add_option_function<std::string>(
          name,
          [&target, name](const std::string& text) {
            try {
              const Vec3 v = parse_vec3(text, name);
              target = {v[0], v[1], v[2]};
            } catch (const Error& e) {
              throw CLI::ValidationError(name, e.what());
            }
          },
          help)
      ->default_str(std::to_string(target[0]) + "," + std::to_string(target[1]) + "," +
                    std::to_string(target[2]));
}

inline BenchApps add_bench_subcommands(CLI::App& parent, bench::BenchCommand& bench_command,
                                       bench::FidelityCommand& fidelity_command,
                                       bench::FigureCommand& figure_command,
                                       bench::ClosedFormCommand& closed_form_command) {
  BenchApps apps;
  apps.bench = parent.add_subcommand(
      "bench", "Speed benchmark: tracing, memory, meshing, one run with its baselines");
  apps.bench->add_flag("--json", bench_command.json, "print one JSON object");
  apps.bench->add_flag("--quick", bench_command.quick, "small meshes and ray counts (smoke test)");
  apps.bench->add_flag("--meshing-1m", bench_command.meshing_1m,
                       "also mesh ~1M tets (slow on 2 cores)");
  // Callbacks, not "!--no-opencl" on the bool: CLI11 showed that as "--no-opencl{false}".
  apps.bench->add_flag_callback(
      "--no-opencl", [&bench_command] { bench_command.opencl = false; }, "skip OpenCL");
  apps.bench->add_option("--markdown", bench_command.markdown,
                         "update the generated part of this file");
  apps.bench->add_option("--json-file", bench_command.json_file, "also write the JSON here");
  apps.fidelity = apps.bench->add_subcommand(
      "fidelity", "Convergence of the mesh tracer against exact geodesics (black hole, hypercone)");
  apps.fidelity->add_option("--rays", fidelity_command.rays, "rays per space")
      ->capture_default_str();
  apps.fidelity->add_option("--seed", fidelity_command.seed, "ray seed")->capture_default_str();
  apps.fidelity->add_flag("--quick", fidelity_command.quick, "coarse series only");
  apps.fidelity->add_flag_callback(
      "--no-opencl", [&fidelity_command] { fidelity_command.opencl = false; }, "skip OpenCL");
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
  apps.fidelity->add_flag_callback(
      "--no-models", [&fidelity_command] { fidelity_command.models = false; },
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
  apps.figure = apps.bench->add_subcommand("figure",
                                           "One view side by side: flat walk | smooth | "
                                           "smooth-quadratic | connection (where it is the "
                                           "space's default) | exact (reference)");
  apps.figure->add_option("--spec", figure_command.spec, "space spec with an exact reference")
      ->capture_default_str();
  add_vec3_option(*apps.figure, "--eye", figure_command.eye, "camera position X,Y,Z (chart)");
  add_vec3_option(*apps.figure, "--look", figure_command.look, "view direction (chart)");
  add_vec3_option(*apps.figure, "--up", figure_command.up, "up direction (chart)");
  apps.figure->add_option("--fov", figure_command.fov_degrees, "horizontal field of view, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 179.0));
  apps.figure->add_option("--width", figure_command.width, "width of each panel")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  apps.figure->add_option("--height", figure_command.height, "height of each panel")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  apps.figure->add_option("-o,--output", figure_command.output, "PNG file to write")
      ->capture_default_str();
  apps.figure->add_flag("--json", figure_command.json, "print the scores as JSON");
  apps.closed_forms = apps.bench->add_subcommand(
      "closed-forms",
      "Metric and glued spaces against closed forms: hyperbolic distances, great circles of S^3, "
      "straight lines in the 3-torus");
  apps.closed_forms->add_flag("--quick", closed_form_command.quick, "two resolutions per space");
  apps.closed_forms->add_flag("--json", closed_form_command.json, "print the JSON, not the table");
  apps.closed_forms
      ->add_option("--markdown", closed_form_command.markdown,
                   "markdown file to update ('' = none)")
      ->capture_default_str();
  apps.closed_forms->add_option("--json-file", closed_form_command.json_file,
                                "also write the JSON here ('' = none)");
  return apps;
}

}  // namespace spacemesh::app
