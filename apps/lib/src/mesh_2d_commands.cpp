#include "spacemesh/app/mesh_2d_commands.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "check_input.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"

namespace spacemesh::app {

namespace {

nlohmann::ordered_json report_json(const Check2DReport& report, const std::string& path) {
  nlohmann::ordered_json j;
  j["file"] = path;
  j["dim"] = 2;
  j["passed"] = report.passed();
  j["boundary_loops"] = report.boundary_loops;
  j["checks"] = nlohmann::ordered_json::array();
  for (const Check2DItem& i : report.items)
    j["checks"].push_back({{"name", i.name}, {"passed", i.passed}, {"detail", i.detail}});
  return j;
}

// The .vtu, and the 2D .bases file when asked; the .bases first, so that a failure there leaves
// neither (a .vtu without its asked-for .bases would look like a finished run).
void write_outputs_2d(const SpaceMesh2D& mesh, const Generate2DCommand& command) {
  if (!command.bases_output.empty()) write_bases_2d(mesh, command.bases_output);
  try {
    write_vtu_2d(mesh, command.output);
  } catch (...) {
    if (!command.bases_output.empty()) std::remove(command.bases_output.c_str());
    throw;
  }
}

// generate --dim 2 surface --surface FILE: the imported surface is the space.
void run_import_2d(const Generate2DCommand& command, std::ostream& out, std::ostream& log) {
  if (command.space != "surface")
    throw Error("--surface applies to the 2D space 'surface' only, not '" + command.space + "'",
                ErrorKind::kUsage);
  if (command.surface.empty())
    throw Error("generate --dim 2 surface needs --surface FILE (OFF, OBJ, STL or PLY)",
                ErrorKind::kUsage);
  if (!command.params.empty() || !command.shortcuts.empty() || !command.domain.empty() ||
      !command.w.empty() || command.max_edge > 0)
    throw Error(
        "the 2D space 'surface' is the file's own triangles: it takes --surface, -o, "
        "--no-check and --quiet (no --param, --rs, --domain, --w or --max-edge)",
        ErrorKind::kUsage);
  AtomicOutput probe(command.output);  // a bad output path fails before the reading
  if (!command.quiet) log << "spacemesh: reading the surface " << command.surface << "\n";
  const SpaceMesh2D mesh = surface_space_2d(read_surface(command.surface));
  const Check2DReport report = check_space_mesh_2d(mesh);
  if (!command.quiet || !report.passed()) log << report.summary();
  if (!report.passed() && !command.no_check)
    throw Error(command.output +
                " not written: the 2D mesh failed its checks (--no-check writes it)");
  write_outputs_2d(mesh, command);
  out << "wrote " << command.output << ": " << mesh.embedding.size() << " vertices, "
      << mesh.triangles.size() << " triangles (2D, the surface " << command.surface
      << ", longest edge " << mesh.max_edge << ", " << report.boundary_loops
      << " boundary loops)\n";
}

}  // namespace

void run_generate_2d(const Generate2DCommand& command, std::ostream& out, std::ostream& log) {
  if (command.space.empty())
    throw Error(
        "generate --dim 2 needs a space (flat, blackhole, wormhole, hypercone, torus, expr or "
        "surface)",
        ErrorKind::kUsage);
  if (command.space == "surface" || !command.surface.empty()) {
    run_import_2d(command, out, log);
    return;
  }
  Space2DOptions options;
  options.space = command.space;
  options.domain = command.domain;
  options.expression = command.w;
  options.max_edge = command.max_edge;
  for (const std::string& p : command.params) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("--param expects NAME=VALUE, got '" + p + "'", ErrorKind::kUsage);
    options.parameters[p.substr(0, eq)] =
        parse_finite(p.substr(eq + 1), "--param " + p.substr(0, eq), ErrorKind::kUsage);
  }
  for (const auto& [name, value] : command.shortcuts) options.parameters[name] = value;
  AtomicOutput probe(command.output);  // a bad output path fails before the meshing
  if (!command.quiet) log << "spacemesh: meshing the 2D space '" << command.space << "'\n";
  const SpaceMesh2D mesh = generate_space_2d(options);
  const Check2DReport report = check_space_mesh_2d(mesh);
  if (!command.quiet || !report.passed()) log << report.summary();
  if (!report.passed() && !command.no_check)
    throw Error(command.output +
                " not written: the 2D mesh failed its checks (--no-check writes it)");
  write_outputs_2d(mesh, command);
  out << "wrote " << command.output << ": " << mesh.chart.size() << " vertices, "
      << mesh.triangles.size() << " triangles (2D, max edge " << mesh.max_edge << " in R^3)\n";
}

bool run_check_2d(const std::string& mesh_path, bool json, std::ostream& out) {
  const SpaceMesh2D mesh = read_mesh_to_check(
      mesh_path, json, out, [](const std::string& path) { return read_vtu_2d(path); });
  const Check2DReport report = check_space_mesh_2d(mesh);
  if (json)
    out << report_json(report, mesh_path).dump(2) << "\n";
  else
    out << mesh_path << " (2D space-mesh)\n" << report.summary();
  return report.passed();
}

void run_info_2d(const std::string& mesh_path, bool json, std::ostream& out) {
  const SpaceMesh2D mesh = read_vtu_2d(mesh_path);
  const Check2DReport report = check_space_mesh_2d(mesh);
  if (json) {
    nlohmann::ordered_json j;
    j["dim"] = 2;
    j["space"] = mesh.space;
    j["parameters"] = mesh.parameters;
    j["vertices"] = mesh.chart.size();
    j["triangles"] = mesh.triangles.size();
    j["max_edge"] = mesh.max_edge;
    j["boundary_names"] = mesh.boundary_names;
    j["boundary_loops"] = report.boundary_loops;
    out << j.dump(2) << "\n";
    return;
  }
  out << "space        " << mesh.space << " (2D)\n"
      << "vertices     " << mesh.chart.size() << "\n"
      << "triangles    " << mesh.triangles.size() << "\n"
      << "max edge     " << mesh.max_edge << " (R^3)\n"
      << "boundaries   ";
  for (size_t b = 0; b < mesh.boundary_names.size(); ++b)
    out << (b ? ", " : "") << mesh.boundary_names[b];
  out << " (" << report.boundary_loops << " loops)\n";
}

}  // namespace spacemesh::app
