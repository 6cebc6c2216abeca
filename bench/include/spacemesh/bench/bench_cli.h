// `spacetrace bench` and `spacetrace bench fidelity` as library calls, so a CLI only parses
// options. Both return a process exit code (0 ok, 1 failure) and never throw for expected
// failures (they print the reason to `log`).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace spacemesh::bench {

struct FidelityCommand {
  int rays = 1000;
  uint64_t seed = 20240605;
  bool quick = false;  // the ctest's coarse series (seconds, not minutes)
  bool opencl = true;  // false: skip the OpenCL path even if a platform exists
  bool json = false;   // print the JSON instead of the markdown table
  // Custom studies: the spaces (empty: both), and series that replace the defaults for each of
  // them (empty: the default series; skip_*: none).
  std::vector<std::string> spaces;
  std::vector<double> uniform, tolerance;
  bool skip_uniform = false, skip_tolerance = false;
  bool models = true;  // also the smooth-launch and smooth-geodesic engines
  int picture_width = 160, picture_height = 120;  // the picture row (0 x 0: none; --quick: 80x60)
  // Files updated: the generated part of the markdown (between the fidelity markers, the rest
  // of the file is kept) and the JSON copy. Empty: write nothing.
  std::string markdown = "docs/fidelity.md";
  std::string json_file = "docs/fidelity.json";
};
int run_fidelity_command(const FidelityCommand& command, std::ostream& out, std::ostream& log);

struct BenchCommand {
  bool json = false;        // print one JSON object instead of the table
  bool quick = false;       // smaller meshes and ray counts (for smoke tests)
  bool meshing_1m = false;  // also the ~1M-tet meshing case (about a minute of TetGen here)
  bool opencl = true;
  std::string markdown;   // if set, update the generated part of this file (performance.md)
  std::string json_file;  // if set, also write the JSON object there
};
int run_bench_command(const BenchCommand& command, std::ostream& out, std::ostream& log);

// Replaces the text between "<!-- NAME:begin -->" and "<!-- NAME:end -->" in `path` with
// `generated`, keeping everything else; creates the file with `preamble` if it does not exist.
// Written atomically.
void update_generated_section(const std::string& path, const std::string& name,
                              const std::string& preamble, const std::string& generated);

}  // namespace spacemesh::bench
