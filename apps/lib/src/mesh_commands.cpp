// The spacemesh subcommands: generate, check and info.
#include "spacemesh/app/mesh_commands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "check_input.h"
#include "spacemesh/app/stage_reporter.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/reports.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/periodic.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"
#include "spacemesh/util/timing.h"

namespace spacemesh::app {

namespace {

// Prints TetGen's refinement progress: one line rewritten in place when `log` is a terminal,
// plain lines otherwise (a log file or a pipe gets no carriage returns).
std::function<void(const RefinementProgress&)> refinement_printer(std::ostream& log,
                                                                  bool terminal) {
  return [&log, terminal](const RefinementProgress& p) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "spacemesh: refining: %s%.0f tets, %.0f tets/s, %.1f s (the memory bound %s "
                  "allows about %.0f tets)",
                  p.done ? "" : "about ", p.tets, p.tets_per_second, p.seconds,
                  format_bytes(static_cast<double>(p.memory_limit)).c_str(), p.max_tets);
    if (terminal)
      log << "\r" << line << "\033[K" << (p.done ? "\n" : "") << std::flush;
    else
      log << line << std::endl;
  };
}

}  // namespace

void run_generate(const GenerateCommand& command, std::ostream& out, std::ostream& log) {
  SpaceSpec spec = command.spec;
  if (!command.space_name.empty()) spec.space = command.space_name;
  if (command.space_name.empty() && !command.has_spec_file)
    throw Error("generate needs a space name or --spec FILE", ErrorKind::kUsage);
  for (const std::string& p : command.params) set_parameter(spec, p, "--param");
  for (const auto& [name, value] : command.shortcuts) spec.parameters[name] = value;
  if (!command.map_text.empty()) {
    std::stringstream in(command.map_text);
    std::string part;
    while (std::getline(in, part, ';')) spec.map_expressions.push_back(part);
  }
  if (!command.metric_text.empty()) {
    // Every ';' separates, so an empty or missing component is counted and refused by name.
    spec.metric_expressions.clear();
    size_t begin = 0;
    for (size_t end; (end = command.metric_text.find(';', begin)) != std::string::npos;
         begin = end + 1)
      spec.metric_expressions.push_back(command.metric_text.substr(begin, end - begin));
    spec.metric_expressions.push_back(command.metric_text.substr(begin));
  }
  // A malformed --periodic is a bad command line (the spec reader names its own key).
  if (!command.spec.periodic.empty()) try {
      parse_periodic_axes(command.spec.periodic, "--periodic");
    } catch (const Error& e) {
      throw Error(e.what(), ErrorKind::kUsage);
    }
  if (!command.spec.twist.empty()) try {
      parse_twist(command.spec.twist, "--twist");
    } catch (const Error& e) {
      throw Error(e.what(), ErrorKind::kUsage);
    }
  // Bad output paths fail now rather than after a long generation (nothing is created).
  for (const std::string* path : {&command.output, &command.boundary_output, &command.bases_output})
    if (!path->empty()) AtomicOutput probe(*path);
  GenerateOptions options;
  options.quiet = command.quiet;
  if (!command.max_memory.empty())
    options.max_memory_bytes = parse_memory_size(command.max_memory, "--max-memory");
  options.progress = [&log](const std::string& m) { log << "spacemesh: " << m << std::endl; };
  // The log is stderr in the app; a terminal there gets one updating line.
  options.refinement_progress =
      refinement_printer(log, &log == &std::cerr && isatty(STDERR_FILENO));
  const GenerateResult result = generate_space(spec, options, read_surface);
  // --quiet keeps the table only when it explains a refusal.
  if (!command.quiet || !result.checks.passed()) log << result.checks.summary();
  if (!result.checks.passed() && !command.no_check)
    throw Error(command.output +
                ": not written, the mesh fails its checks (use --no-check to force)");
  // Poor R^4 quality is worth a word even under --quiet: the mesh is written, but rays bend.
  const std::string warning = r4_quality_warning(mesh_info(result.mesh));
  if (!warning.empty()) log << "spacemesh: warning: " << warning << std::endl;
  const auto write_start = std::chrono::steady_clock::now();
  // Writing a large mesh takes seconds (about 2 s per 100k tets with --bases): past a second,
  // each stage is told with its fraction and the time left (quiet runs print nothing).
  const bool terminal = &log == &std::cerr && isatty(STDERR_FILENO);
  auto reporter = [&](const std::string& file,
                      StageWords words = {"spacemesh", "writing", "wrote"}) {
    return std::make_unique<StageReporter>(log, std::move(words), file, terminal,
                                           command.quiet ? 1e300 : 1.0);
  };
  // Packed before anything is written, so a mesh the tracer cannot use leaves no .vtu either.
  const PackedMesh packed = [&] {
    if (command.bases_output.empty()) return PackedMesh{};
    // Packing tells no fraction: a large mesh says first that it is packing (2 s per 200k tets).
    if (!command.quiet && result.mesh.tets.size() >= 200000)
      log << "spacemesh: packing the bases of " << result.mesh.tets.size() << " tets for "
          << command.bases_output << std::endl;
    const auto packing = reporter(command.bases_output, {"spacemesh", "packing", "packed"});
    packing->update("packing", -1);
    PackedMesh p = pack_bases(result.mesh);
    packing->finish();
    return p;
  }();
  {
    const auto writing = reporter(command.output);
    VtuWriteOptions vtu;
    vtu.compress = command.compress;
    vtu.progress = writing->callback();
    write_vtu(result.mesh, command.output, vtu);
    writing->finish();
  }
  if (!command.boundary_output.empty()) write_boundary_vtp(result.mesh, command.boundary_output);
  if (!command.bases_output.empty()) {
    const auto writing = reporter(command.bases_output);
    write_bases_file(packed, command.bases_output, writing->callback());
    writing->finish();
  }
  const double writing = seconds_since(write_start);
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: %zu vertices, %zu tets; TetGen %.3f s, overhead %.3f s, checks %.3f s, "
                "write %.3f s; max distance from the space %.3g\n",
                command.output.c_str(), result.mesh.chart.size(), result.mesh.tets.size(),
                result.tetgen_seconds, result.overhead_seconds, result.checks.seconds, writing,
                result.max_deviation);
  std::string summary = line;
  // A metric space has no embedding to be distant from: say what its geometry is instead.
  if (!result.mesh.has_embedding()) {
    const size_t cut = summary.find("; max distance from the space");
    if (cut != std::string::npos)
      summary =
          summary.substr(0, cut) + "; edge lengths from the metric (5-point Gauss-Legendre)\n";
  }
  out << summary << std::flush;
}

bool run_check(const std::string& mesh_path, bool json, std::ostream& out) {
  const SpaceMesh mesh = read_mesh_to_check(mesh_path, json, out,
                                            [](const std::string& path) { return read_vtu(path); });
  const CheckReport report = check_mesh(mesh);
  out << (json ? check_report_json(report, mesh_path) + "\n" : report.summary());
  return report.passed();
}

void run_info(const std::string& mesh_path, bool json, std::ostream& out) {
  const SpaceMesh mesh = read_vtu(mesh_path);
  const MeshInfo summary = mesh_info(mesh);
  const std::string warning = r4_quality_warning(summary);
  if (json) {
    nlohmann::json j = nlohmann::json::parse(mesh_info_json(summary, mesh.metadata));
    j["warnings"] = nlohmann::json::array();
    if (!warning.empty()) j["warnings"].push_back(warning);
    out << j.dump(2) << "\n";
  } else {
    out << mesh_info_text(summary, mesh.metadata);
    if (!warning.empty()) out << "warning: " << warning << "\n";
  }
}

}  // namespace spacemesh::app
