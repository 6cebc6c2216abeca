// spacemesh: generate, check and summarise space-meshes. Options in, library calls, exit codes out.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "spacemesh/io/reports.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/error.h"
#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/tracer/bases.h"

using namespace spacemesh;

namespace {

std::string spaces_help() {
  std::ostringstream s;
  s << "Spaces:\n";
  for (const SpaceInfo& info : list_spaces()) {
    s << "  " << info.name << ": " << info.summary << "\n    chart: " << info.chart << "\n";
    for (const ParameterInfo& p : info.parameters)
      s << "    --param " << p.name << "=" << p.default_value << "  " << p.meaning << "\n";
    if (!info.default_domain.empty()) s << "    default domain: " << info.default_domain << "\n";
  }
  return s.str();
}

void split_param(const std::string& text, SpaceSpec& spec) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--param expects NAME=VALUE, got '" + text + "'", ErrorKind::kUsage);
  const std::string value = text.substr(eq + 1);
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw Error("--param " + text + ": '" + value + "' is not a finite number");
  spec.parameters[text.substr(0, eq)] = v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "spacemesh: build piecewise-linear space-meshes of curved 3D spaces embedded in R^4"};
  app.require_subcommand(1);
  app.footer(spaces_help());

  SpaceSpec spec;
  std::string space_name, spec_file, output, boundary_out, bases_out, map_text;
  std::vector<std::string> params;
  double rs = 0, r_in = 0, r_out = 0, k = 0;
  bool no_check = false, quiet = false, compress = false;
  auto* gen = app.add_subcommand("generate", "generate a space-mesh and write it as .vtu");
  gen->add_option("space", space_name, "space name (see below); optional with --spec");
  gen->add_option("--spec", spec_file, "TOML space file (data/spaces/*.toml)");
  gen->add_option("--domain", spec.domain, "box:X0,Y0,Z0,X1,Y1,Z1 | ball:R | shell:R0,R1");
  gen->add_option("--param", params, "space or expression parameter NAME=VALUE (repeatable)");
  gen->add_option("--rs", rs, "Schwarzschild radius (same as --param rs=...)");
  gen->add_option("--r-in", r_in, "inner radius (same as --param r_in=...)");
  gen->add_option("--r-out", r_out, "outer radius (same as --param r_out=...)");
  gen->add_option("--k", k, "hypercone slope (same as --param k=...)");
  gen->add_option("--w", spec.w_expression, "expr/surfaces: w = f(x,y,z,r; params) (muparser)");
  gen->add_option("--map", map_text, "expr: full map \"X;Y;Z;W\" of four expressions");
  gen->add_option("--outer", spec.outer_surface, "surfaces: outer boundary (OFF/OBJ/STL/PLY)");
  gen->add_option("--inner", spec.inner_surfaces, "surfaces: a hole's boundary (repeatable)");
  gen->add_option("--max-volume", spec.resolution.max_volume, "TetGen max tet volume (chart)");
  gen->add_option("--quality", spec.resolution.quality, "TetGen radius-edge bound (0 = off)");
  gen->add_option("--min-dihedral", spec.resolution.min_dihedral,
                  "TetGen minimum dihedral angle, degrees (against slivers)");
  gen->add_option("--max-edge", spec.resolution.max_edge, "max tet edge length, in R^4");
  gen->add_option("--tolerance", spec.resolution.tolerance,
                  "refine until |embedding - linear interpolation| <= E inside every tet");
  gen->add_option("--sphere-subdivisions", spec.resolution.sphere_subdivisions,
                  "icosphere level of spherical boundaries");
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
        const SpaceSpec cli = spec;  // command-line resolution and names override the file
        spec = parse_spec_file(spec_file);
        if (!cli.domain.empty()) spec.domain = cli.domain;
        if (gen->count("--max-volume")) spec.resolution.max_volume = cli.resolution.max_volume;
        if (gen->count("--quality")) spec.resolution.quality = cli.resolution.quality;
        if (gen->count("--min-dihedral"))
          spec.resolution.min_dihedral = cli.resolution.min_dihedral;
        if (gen->count("--max-edge")) spec.resolution.max_edge = cli.resolution.max_edge;
        if (gen->count("--tolerance")) spec.resolution.tolerance = cli.resolution.tolerance;
        if (gen->count("--steps")) spec.steps = cli.steps;
        if (gen->count("--spacing")) spec.spacing = cli.spacing;
        if (gen->count("--subdivisions")) spec.subdivisions = cli.subdivisions;
      }
      if (!space_name.empty()) spec.space = space_name;
      if (space_name.empty() && spec_file.empty())
        throw Error("generate needs a space name or --spec FILE", ErrorKind::kUsage);
      for (const std::string& p : params) split_param(p, spec);
      const struct {
        const char* option;
        const char* name;
        double value;
      } sugar[] = {{"--rs", "rs", rs},
                   {"--r-in", "r_in", r_in},
                   {"--r-out", "r_out", r_out},
                   {"--k", "k", k}};
      for (const auto& s : sugar)
        if (gen->count(s.option)) spec.parameters[s.name] = s.value;
      if (!map_text.empty()) {
        std::stringstream in(map_text);
        std::string part;
        while (std::getline(in, part, ';')) spec.map_expressions.push_back(part);
      }
      GenerateOptions options;
      options.quiet = quiet;
      options.progress = [](const std::string& m) { std::cerr << "spacemesh: " << m << std::endl; };
      const GenerateResult result = generate_space(spec, options, read_surface);
      std::cerr << result.checks.summary();
      if (!result.checks.passed() && !no_check)
        throw Error(output + ": not written, the mesh fails its checks (use --no-check to force)");
      const auto write_start = std::chrono::steady_clock::now();
      write_vtu(result.mesh, output, {compress, true});
      if (!boundary_out.empty()) write_boundary_vtp(result.mesh, boundary_out);
      if (!bases_out.empty()) write_bases_file(result.mesh, bases_out);
      const std::chrono::duration<double> writing = std::chrono::steady_clock::now() - write_start;
      std::printf(
          "%s: %zu vertices, %zu tets; TetGen %.3f s, overhead %.3f s, checks %.3f s, "
          "write %.3f s; max embedding deviation %.3g\n",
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
