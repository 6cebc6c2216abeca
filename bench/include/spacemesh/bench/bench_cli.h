// `spacetrace bench` and `spacetrace bench fidelity` as library calls, so a CLI only parses
// options. Both return a process exit code (0 ok, 1 failure) and never throw for expected
// failures (they print the reason to `log`).
#pragma once

#include <array>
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

// `spacetrace bench closed-forms`: the metric and glued spaces against their closed forms
// (closed_forms.h), as a table, written between the closed-forms markers of `markdown`.
struct ClosedFormCommand {
  bool quick = false;                         // two resolutions per space (the ctest)
  bool json = false;                          // print the JSON instead of the markdown table
  std::string markdown = "docs/fidelity.md";  // '' = none
  std::string json_file;                      // '' = none
};
int run_closed_form_command(const ClosedFormCommand& command, std::ostream& out, std::ostream& log);

struct BenchCommand {
  bool json = false;        // print one JSON object instead of the table
  bool quick = false;       // smaller meshes and ray counts (for smoke tests)
  bool meshing_1m = false;  // also the ~1M-tet meshing case (about a minute of TetGen here)
  bool opencl = true;
  std::string markdown;   // if set, update the generated part of this file (performance.md)
  std::string json_file;  // if set, also write the JSON object there
};
int run_bench_command(const BenchCommand& command, std::ostream& out, std::ostream& log);

// `spacetrace bench figure`: one pinhole view of a space with an exact reference, three panels
// side by side (flat walk with the affine launch | smooth geodesics with the smooth launch |
// the exact image from the reference), checker shade, and each walked panel's pixel scores
// against the exact one printed to `out`.
struct FigureCommand {
  std::string spec = "data/spaces/blackhole.toml";  // the space and its mesh resolution
  std::array<double, 3> eye{0, -7, 0}, look{0, 1, 0}, up{0, 0, 1};  // the demo's black hole view
  double fov_degrees = 90;
  int width = 640, height = 480;  // each panel
  std::string output = "docs/blackhole_flat_smooth_exact.png";
  bool json = false;  // print the scores as one JSON object
};
int run_figure_command(const FigureCommand& command, std::ostream& out, std::ostream& log);

// Replaces the text between "<!-- NAME:begin -->" and "<!-- NAME:end -->" in `path` with
// `generated`, keeping everything else; creates the file with `preamble` if it does not exist.
// Written atomically.
void update_generated_section(const std::string& path, const std::string& name,
                              const std::string& preamble, const std::string& generated);

}  // namespace spacemesh::bench
