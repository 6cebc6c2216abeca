// The speed benchmark: one run on one machine, every engine beside its baselines. Tracing
// (rays/s, crossings/s, ns per crossing) for the CPU reference on one and on all threads,
// OpenCL in float, and odeint on the smooth metric at matched accuracy; a 1920x1080 frame;
// memory per tet; meshing time split into TetGen and spacemesh's own overhead; check throughput.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace spacemesh::bench {

struct SpeedOptions {
  bool quick = false;       // small meshes and ray counts
  bool meshing_1m = false;  // the ~1M-tet meshing case
  bool opencl = true;
  double min_seconds = 1.0;  // repeat each timed walk until at least this long
  std::function<void(const std::string&)> progress;
};

struct TracingEntry {
  std::string engine;  // "cpu-1thread" | "cpu-all-threads" | "opencl" | "odeint"
  std::string space;
  size_t tets = 0;  // of the mesh the rays were traced in (odeint: the mesh it is matched to)
  unsigned threads = 1;
  std::string precision;  // "double" | "float"
  size_t rays = 0;
  double crossings = 0;  // face crossings per ray walk, summed (odeint: the mesh tracer's)
  double seconds = 0;    // per pass over the rays
  double rays_per_s = 0, crossings_per_s = 0, ns_per_crossing = 0;
  // Black hole only: median exit-position error (rad) on the fidelity-style rays, and for
  // odeint the tolerance that matches the mesh's error and its mean steps per ray.
  double median_error = -1;
  double tolerance = 0;
  double steps_per_ray = 0;
};

struct FrameEntry {
  std::string engine, space;
  size_t tets = 0;
  int width = 1920, height = 1080;
  double ray_setup_seconds = 0;  // the Camera (eye location and frame)
  double walk_seconds = 0;       // trace_frame: making the rays and walking them
  double shade_seconds = 0;      // shade_samples, the default checker shade
  double png_seconds = 0;        // encoding the image as PNG and writing it (a temporary file)
  double total_seconds = 0;      // all four
};

struct MemoryEntry {
  std::string space;
  size_t tets = 0, vertices = 0;
  double packed_bases = 0;        // PackedMesh::bases (double), bytes per tet
  double kernel_float_bases = 0;  // what the float walkers upload/hold
  double face_boundary = 0;       // per half-face boundary ids
  double connectivity = 0;        // PackedMesh::tets
  double vertex_data = 0;         // chart + embedding per vertex, spread over the tets
  double locator = 0;             // PointLocator grid (heap growth while building it)
  double cpu_walker = 0;          // heap growth of make_cpu_walker (its own copy of the bases)
  double cpu_walker_compact = 0;  // the same with WalkLayout::kCompact (one record per tet)
  // Everything each walk reads per tet (walk_footprint: kernel records, face ids, smooth records
  // for the smooth model, vertex data amortised): the float walk (OpenCL, float CPU build) and
  // the double CPU walk, flat and smooth.
  double float_walk = 0, double_walk = 0;
  double float_smooth_walk = 0, double_smooth_walk = 0;
  // The flat walk in the compact layout (walk_compact.h, WalkLayout::kCompact): the float one is
  // what the OpenCL walker (and the float CPU build) reads, the double one the CPU walker's.
  double float_compact_walk = 0, double_compact_walk = 0;
};

struct MeshingEntry {
  std::string space;
  double parameter = 0;  // max_edge
  size_t tets = 0;
  double tetgen_seconds = 0;
  double lift_refine_seconds = 0;  // GenerateResult::overhead_seconds
  double check_seconds = 0, bases_seconds = 0, vtu_seconds = 0;
  double overhead_seconds = 0;  // the sum of the four above
  double overhead_ratio = 0;    // overhead / TetGen
  double check_tets_per_s = 0;
};

// One optimisation measured against its baseline in the same run: the wormhole frame rays
// (480x270) on one engine, with the change off (before) and on (after), all else equal.
struct AblationEntry {
  std::string change;  // e.g. "tets in Morton order"
  std::string engine;  // "cpu-1thread" | "opencl"
  double before_crossings_per_s = 0, after_crossings_per_s = 0;
  double gain = 0;  // after / before
};

struct Target {
  std::string name;
  double value = 0, goal = 0;
  bool met = false;
};

struct SpeedReport {
  std::string machine, opencl_device;
  std::vector<TracingEntry> tracing;
  std::vector<FrameEntry> frames;
  std::vector<MemoryEntry> memory;
  std::vector<MeshingEntry> meshing;
  std::vector<AblationEntry> ablation;
  std::vector<Target> targets;
  // Ratios within this run.
  double opencl_vs_1thread = 0, all_threads_vs_1thread = 0, mesh_vs_odeint = 0;
};

SpeedReport run_speed_benchmark(const SpeedOptions& options);
std::string speed_markdown(const SpeedReport& report);
std::string speed_json(const SpeedReport& report);

}  // namespace spacemesh::bench
