// spacemesh: generate, check and summarise space-meshes. Options in, library calls, exit codes out.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/reports.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/bases.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"

using namespace spacemesh;

namespace {

// A bound given on the command line must bound something (leaving the option out means none).
const CLI::Validator kPositive(
    [](std::string& text) {
      double v = 0;
      const bool ok = CLI::detail::lexical_cast(text, v) && v > 0 && std::isfinite(v);
      return ok ? std::string() : "must be a finite number > 0, got '" + text + "'";
    },
    "> 0", "positive");

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "spacemesh: build piecewise-linear space-meshes of curved 3D spaces embedded in R^4"};
  app.require_subcommand(1);
  app.footer(spaces_help_text());

  SpaceSpec spec;
  std::string space_name, spec_file, output, boundary_out, bases_out, map_text, max_memory;
  std::vector<std::string> params;
  bool no_check = false, quiet = false, compress = false;
  auto* gen = app.add_subcommand("generate", "generate a space-mesh and write it as .vtu");
  gen->add_option("space", space_name, "space name (see below); optional with --spec");
  gen->add_option("--spec", spec_file, "TOML space file (data/spaces/*.toml)");
  gen->add_option("--domain", spec.domain, "box:X0,Y0,Z0,X1,Y1,Z1 | ball:R | shell:R0,R1");
  gen->add_option("--param", params, "space or expression parameter NAME=VALUE (repeatable)");
  const char* const sugar[][3] = {{"--rs", "rs", "Schwarzschild radius"},
                                  {"--r-in", "r_in", "inner radius"},
                                  {"--r-out", "r_out", "outer radius"},
                                  {"--k", "k", "hypercone slope"}};
  std::map<std::string, double> sugar_values;
  for (const auto& [option, name, meaning] : sugar)
    gen->add_option(option, sugar_values[name],
                    std::string(meaning) + " (same as --param " + name + "=...)");
  gen->add_option("--w", spec.w_expression, "expr/surfaces: w = f(x,y,z,r; params) (muparser)");
  gen->add_option("--map", map_text, "expr: full map \"X;Y;Z;W\" of four expressions");
  gen->add_option("--outer", spec.outer_surface, "surfaces: outer boundary (OFF/OBJ/STL/PLY)");
  gen->add_option("--inner", spec.inner_surfaces, "surfaces: a hole's boundary (repeatable)");
  gen->add_option("--max-volume", spec.resolution.max_volume, "TetGen max tet volume (chart)")
      ->check(kPositive);
  gen->add_option("--quality", spec.resolution.quality, "TetGen radius-edge bound (0 = off)");
  gen->add_option("--min-dihedral", spec.resolution.min_dihedral,
                  "TetGen minimum dihedral angle, degrees (against slivers)");
  gen->add_option("--max-edge", spec.resolution.max_edge, "max tet edge length, in R^4")
      ->check(kPositive);
  gen->add_option("--tolerance", spec.resolution.tolerance,
                  "refine until |embedding - linear interpolation| <= E inside every tet")
      ->check(kPositive);
  gen->add_option("--sphere-subdivisions", spec.resolution.sphere_subdivisions,
                  "icosphere level of spherical boundaries")
      ->check(CLI::Range(0, 8));
  gen->add_option("--max-memory", max_memory,
                  "refuse meshes estimated to need more memory than SIZE (512M, 4G; default: $" +
                      std::string(kMaxMemoryVariable) + " or half the RAM)");
  gen->add_option("--steps", spec.steps, "extrusion recipes: number of extrusion steps");
  gen->add_option("--spacing", spec.spacing, "extrusion recipes: linear | quadratic");
  gen->add_option("--subdivisions", spec.subdivisions, "extrusion recipes: icosphere/cube level");
  gen->add_option("-o,--output", output, "output .vtu")->required();
  gen->add_option("--boundary", boundary_out, "also write the boundary faces as .vtp");
  gen->add_option("--bases", bases_out, "also write the tracer's packed bases (.bases)");
  gen->add_flag("--compress", compress, "zlib-compress the .vtu appended data");
  gen->add_flag("--no-check", no_check, "write the mesh even if a check fails");
  gen->add_flag("--quiet", quiet, "no progress on stderr");

  std::string mesh_file;
  bool json = false;
  auto* check = app.add_subcommand("check", "run every validity check; exit 0 only if all pass");
  check->add_option("mesh", mesh_file, "mesh .vtu")->required();
  check->add_flag("--json", json, "print the report as JSON");
  auto* info = app.add_subcommand("info", "counts, bounding boxes, quality and boundaries");
  info->add_option("mesh", mesh_file, "mesh .vtu")->required();
  info->add_flag("--json", json, "print as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*gen) {
      if (!spec_file.empty()) {
        // The file first, then the same command line again on top of it: CLI11 assigns only the
        // options that were given, so every option after --spec overrides the file.
        spec = parse_spec_file(spec_file);
        app.parse(argc, argv);
      }
      if (!space_name.empty()) spec.space = space_name;
      if (space_name.empty() && spec_file.empty())
        throw Error("generate needs a space name or --spec FILE", ErrorKind::kUsage);
      for (const std::string& p : params) set_parameter(spec, p, "--param");
      for (const auto& [option, name, meaning] : sugar)
        if (gen->count(option)) spec.parameters[name] = sugar_values[name];
      if (!map_text.empty()) {
        std::stringstream in(map_text);
        std::string part;
        while (std::getline(in, part, ';')) spec.map_expressions.push_back(part);
      }
      // Bad output paths fail now rather than after a long generation (nothing is created).
      for (const std::string* path : {&output, &boundary_out, &bases_out})
        if (!path->empty()) AtomicOutput probe(*path);
      GenerateOptions options;
      options.quiet = quiet;
      if (!max_memory.empty())
        options.max_memory_bytes = parse_memory_size(max_memory, "--max-memory");
      options.progress = [](const std::string& m) { std::cerr << "spacemesh: " << m << std::endl; };
      const GenerateResult result = generate_space(spec, options, read_surface);
      std::cerr << result.checks.summary();
      if (!result.checks.passed() && !no_check)
        throw Error(output + ": not written, the mesh fails its checks (use --no-check to force)");
      const auto write_start = std::chrono::steady_clock::now();
      // Packed before anything is written, so a mesh the tracer cannot use leaves no .vtu either.
      const PackedMesh packed = bases_out.empty() ? PackedMesh{} : pack_bases(result.mesh);
      write_vtu(result.mesh, output, {compress, true});
      if (!boundary_out.empty()) write_boundary_vtp(result.mesh, boundary_out);
      if (!bases_out.empty()) write_bases_file(packed, bases_out);
      const std::chrono::duration<double> writing = std::chrono::steady_clock::now() - write_start;
      std::printf(
          "%s: %zu vertices, %zu tets; TetGen %.3f s, overhead %.3f s, checks %.3f s, "
          "write %.3f s; max distance from the space %.3g\n",
          output.c_str(), result.mesh.chart.size(), result.mesh.tets.size(), result.tetgen_seconds,
          result.overhead_seconds, result.checks.seconds, writing.count(), result.max_deviation);
      return 0;
    }
    const SpaceMesh mesh = read_vtu(mesh_file);
    if (*check) {
      const CheckReport report = check_mesh(mesh);
      std::cout << (json ? check_report_json(report, mesh_file) + "\n" : report.summary());
      return report.passed() ? 0 : 1;
    }
    const MeshInfo summary = mesh_info(mesh);
    std::cout << (json ? mesh_info_json(summary, mesh.metadata) + "\n"
                       : mesh_info_text(summary, mesh.metadata));
    return 0;
  } catch (const Error& e) {
    std::cerr << "spacemesh: error: " << e.what() << std::endl;
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "spacemesh: error: " << e.what() << std::endl;
    return 1;
  }
}
