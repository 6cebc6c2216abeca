// The spacemesh subcommands as calls, so apps/spacemesh_main.cpp only declares its options.
// Every failure is a spacemesh::Error whose message speaks in flags.
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/spaces.h"

namespace spacemesh::app {

struct GenerateCommand {
  SpaceSpec spec;          // from --spec FILE (if given) with every other option applied on top
  std::string space_name;  // overrides spec.space when set
  bool has_spec_file = false;
  std::vector<std::string> params;          // "NAME=VALUE", from --param
  std::map<std::string, double> shortcuts;  // parameters given through --rs, --r-in, ...
  std::string map_text;                     // "X;Y;Z;W"
  std::string metric_text;                  // "g11;g12;g13;g22;g23;g33"
  std::string output, boundary_output, bases_output;
  std::string max_memory;  // "4G"; empty: $SPACEMESH_MAX_MEMORY, else half the RAM
  bool compress = false, no_check = false, quiet = false;
};
// Generates, checks and writes the mesh (.vtu, and the .vtp boundary and .bases if asked),
// printing progress and the check summary to `log` and the one-line result to `out`.
void run_generate(const GenerateCommand& command, std::ostream& out, std::ostream& log);

// Prints the check report (JSON or text) to `out`; returns whether every check passed.
bool run_check(const std::string& mesh_path, bool json, std::ostream& out);

// Prints counts, bounding boxes, quality and boundaries (JSON or text) to `out`.
void run_info(const std::string& mesh_path, bool json, std::ostream& out);

}  // namespace spacemesh::app
