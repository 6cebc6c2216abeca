// The speed benchmark (see speed.h). Every figure in one report comes from this one process.
#include "spacemesh/bench/speed.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench_internal.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/footprint.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::bench {

namespace ref = spacemesh::reference;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr int32_t kMaxSteps = 100000;

// Heap bytes in use (small-block arena plus mmapped chunks): large vectors are mmapped.
size_t heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

struct Mesh {
  std::string space;
  double max_edge = 0;
  GenerateResult result;
  PackedMesh packed;
  std::unique_ptr<PointLocator> locator;
  double locator_bytes = 0;
};

// A built-in space meshed to an R^4 edge bound, quietly.
GenerateResult generate_at_edge(const std::string& space, double max_edge, bool run_checks,
                                bool reorder_for_locality = true) {
  SpaceSpec spec;
  spec.space = space;
  spec.resolution.max_edge = max_edge;
  GenerateOptions gen;
  gen.quiet = true;
  gen.run_checks = run_checks;
  gen.reorder_for_locality = reorder_for_locality;
  return generate_space(spec, gen);
}

// `result` given: packs that mesh (for the ablation's TetGen-order baseline) instead of
// generating one.
std::unique_ptr<Mesh> make_mesh(const std::string& space, double max_edge,
                                const GenerateResult* result = nullptr) {
  auto m = std::make_unique<Mesh>();
  m->space = space;
  m->max_edge = max_edge;
  m->result = result ? *result : generate_at_edge(space, max_edge, /*run_checks=*/false);
  m->packed = pack_bases(m->result.mesh);
  const size_t before = heap_bytes();
  m->locator = std::make_unique<PointLocator>(m->packed);
  m->locator_bytes = static_cast<double>(heap_bytes() - std::min(heap_bytes(), before));
  return m;
}

// The chart vector of barycentric direction d in `base` (the inverse of chart_ray's mapping).
Vec3 chart_direction(const PackedMesh& packed, const RayStart& r) {
  const BaseVertices v = base_vertices(r.base % kBasesPerTet);
  const Tet& tet = packed.tets[r.base / kBasesPerTet];
  const Vec3& a = packed.chart[tet[v.a]];
  const Vec3* o[3] = {&packed.chart[tet[v.b]], &packed.chart[tet[v.c]], &packed.chart[tet[v.e]]};
  Vec3 out{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) out[c] += r.direction[k] * ((*o[k])[c] - a[c]);
  return out;
}

struct Timed {
  std::vector<RayHit> hits;
  double seconds = 0;  // per pass
  double crossings = 0;
};

Timed time_walk(Walker& walker, const std::vector<RayStart>& rays, double min_seconds) {
  Timed t;
  // One untimed pass: first-touch page faults, OpenCL buffer creation and kernel warm-up.
  t.hits = walker.walk(rays, kMaxSteps);
  int passes = 0;
  double total = 0;
  do {
    const auto t0 = Clock::now();
    t.hits = walker.walk(rays, kMaxSteps);
    total += since(t0);
    ++passes;
  } while (total < min_seconds && passes < 50);
  t.seconds = total / passes;
  for (const RayHit& h : t.hits) t.crossings += h.crossings;
  return t;
}

TracingEntry entry(const std::string& engine, const Mesh& m, unsigned threads,
                   const std::string& precision, size_t rays, const Timed& t) {
  TracingEntry e;
  e.engine = engine;
  e.space = m.space;
  e.tets = m.packed.tet_count();
  e.threads = threads;
  e.precision = precision;
  e.rays = rays;
  e.crossings = t.crossings;
  e.seconds = t.seconds;
  e.rays_per_s = static_cast<double>(rays) / t.seconds;
  e.crossings_per_s = t.crossings / t.seconds;
  e.ns_per_crossing = t.crossings > 0 ? 1e9 * t.seconds / t.crossings : 0;
  return e;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The rays of a camera in the order trace_frame walks them (8x8 tiles).
std::vector<RayStart> tiled_rays(const Camera& camera) {
  std::vector<RayStart> rays;
  for (uint32_t pixel : frame_walk_order(camera.width(), camera.height()))
    rays.push_back(camera.pixel_ray(static_cast<int>(pixel % camera.width()),
                                    static_cast<int>(pixel / camera.width())));
  return rays;
}

// The registry's view of the space (meshing/spaces.h), at the frame's size.
CameraSpec camera_for(const std::string& space, int width, int height) {
  const std::optional<ViewPoint>& view = space_info(space).view;
  if (!view) throw std::invalid_argument("bench: space '" + space + "' has no default view");
  CameraSpec c;
  c.eye = view->eye;
  c.look = view->look;
  c.up = view->up;
  c.fov_degrees = view->fov_degrees;
  c.width = width;
  c.height = height;
  return c;
}

// `count` balls in the black hole's space (the chart shell 1 < |p| < 10): a ring of radius 4 in
// the plane z = 0 for up to a dozen, else small balls scattered through the shell (seeded), so
// that the rows with objects walk the same rays among more and more candidates.
std::vector<SceneObject> bench_balls(int count) {
  std::vector<SceneObject> balls;
  uint64_t state = 12345;
  auto uniform = [&state] {  // a fixed LCG, so every run places the same balls
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int k = 0; k < count; ++k) {
    SceneObject b;
    b.name = "ball" + std::to_string(k);
    if (count <= 12) {
      const double a = 2 * M_PI * k / count;
      b.center = {4 * std::cos(a), 4 * std::sin(a), 0};
      b.radius = 0.5;
    } else {
      const double r = 1.8 + 7.4 * uniform(), z = 2 * uniform() - 1, phi = 2 * M_PI * uniform();
      const double s = std::sqrt(1 - z * z);
      b.center = {r * s * std::cos(phi), r * s * std::sin(phi), r * z};
      b.radius = 0.08;
    }
    balls.push_back(b);
  }
  return balls;
}

// The same balls as triangle meshes (mesh objects: each an icosphere of 1280 triangles, walked
// through its bounding volume hierarchy and intersected with Moller-Trumbore in the kernel).
std::vector<SceneObject> bench_mesh_balls(int count) {
  std::vector<SceneObject> meshes;
  for (const SceneObject& ball : bench_balls(count)) {
    const ObjectSurface surface = object_surface(ball);
    SceneObject m;
    m.name = ball.name + "_mesh";
    m.shape = ObjectShape::kMesh;
    m.file = "icosphere";
    m.mesh_vertices = surface.vertices;
    m.mesh_faces = surface.faces;
    meshes.push_back(std::move(m));
  }
  return meshes;
}

}  // namespace

SpeedReport run_speed_benchmark(const SpeedOptions& o) {
  SpeedReport report;
  report.machine = machine_description();
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  std::optional<OpenClDeviceInfo> device;
  if (o.opencl) {
    const auto devices = list_opencl_devices();
    if (!devices.empty()) {
      device = devices.front();
      report.opencl_device = device->platform_name + " / " + device->device_name;
    }
  }
  const unsigned all_threads = std::max(1u, std::thread::hardware_concurrency());
  const int cam_w = o.quick ? 160 : 480, cam_h = o.quick ? 90 : 270;

  auto trace_engines = [&](Mesh& m, std::vector<RayStart>& rays, Timed* one_thread_out,
                           std::unique_ptr<Walker>* all_out, std::unique_ptr<Walker>* cl_out) {
    auto w1 = make_cpu_walker(m.packed, Precision::kDouble, 1);
    Timed t1 = time_walk(*w1, rays, o.min_seconds);
    report.tracing.push_back(entry("cpu-1thread", m, 1, "double", rays.size(), t1));
    say(m.space + ": cpu-1thread " + std::to_string(report.tracing.back().crossings_per_s) +
        " crossings/s");
    auto wa = make_cpu_walker(m.packed, Precision::kDouble, 0);
    Timed ta = time_walk(*wa, rays, o.min_seconds);
    report.tracing.push_back(entry("cpu-all-threads", m, all_threads, "double", rays.size(), ta));
    say(m.space + ": cpu-all-threads " + std::to_string(report.tracing.back().crossings_per_s) +
        " crossings/s");
    // The compact layout (walk_compact.h, WalkLayout::kCompact) on the same rays and threads.
    for (const unsigned threads : {1u, 0u}) {
      auto wk = make_cpu_walker(m.packed, Precision::kDouble, threads, GeodesicModel::kFlat, 0,
                                WalkLayout::kCompact);
      const std::string engine = threads == 1 ? "cpu-1thread-compact" : "cpu-all-threads-compact";
      report.tracing.push_back(entry(engine, m, threads == 1 ? 1 : all_threads, "double",
                                     rays.size(), time_walk(*wk, rays, o.min_seconds)));
      say(m.space + ": " + engine + " " + std::to_string(report.tracing.back().crossings_per_s) +
          " crossings/s");
    }
    if (device) {
      auto wc = make_opencl_walker(m.packed, device->platform, device->device, Precision::kFloat);
      Timed tc = time_walk(*wc, rays, o.min_seconds);
      report.tracing.push_back(entry("opencl", m, all_threads, "float", rays.size(), tc));
      say(m.space + ": opencl " + std::to_string(report.tracing.back().crossings_per_s) +
          " crossings/s");
      if (cl_out) *cl_out = std::move(wc);
      // The compact layout on the device (walk.cl's sm_walk_rays_compact), float as above.
      auto wk = make_opencl_walker(m.packed, device->platform, device->device, Precision::kFloat,
                                   std::nullopt, GeodesicModel::kFlat, 0, WalkLayout::kCompact);
      report.tracing.push_back(entry("opencl-compact", m, all_threads, "float", rays.size(),
                                     time_walk(*wk, rays, o.min_seconds)));
      say(m.space + ": opencl-compact " + std::to_string(report.tracing.back().crossings_per_s) +
          " crossings/s");
    }
    // The smooth geodesic model on the same rays and engines, for its cost against flat.
    if (has_vertex_normals(m.packed)) {
      auto s1 = make_cpu_walker(m.packed, Precision::kDouble, 1, GeodesicModel::kSmooth);
      report.tracing.push_back(entry("cpu-1thread-smooth", m, 1, "double", rays.size(),
                                     time_walk(*s1, rays, o.min_seconds)));
      auto sa = make_cpu_walker(m.packed, Precision::kDouble, 0, GeodesicModel::kSmooth);
      report.tracing.push_back(entry("cpu-all-threads-smooth", m, all_threads, "double",
                                     rays.size(), time_walk(*sa, rays, o.min_seconds)));
      if (device) {
        auto sc = make_opencl_walker(m.packed, device->platform, device->device, Precision::kFloat,
                                     std::nullopt, GeodesicModel::kSmooth);
        report.tracing.push_back(entry("opencl-smooth", m, all_threads, "float", rays.size(),
                                       time_walk(*sc, rays, o.min_seconds)));
      }
      say(m.space + ": smooth cpu-1thread " +
          std::to_string(report.tracing.back().crossings_per_s) + " crossings/s (last engine)");
    }
    // The quadratic-normal model, the default on a built-in space (where the connection is not
    // taken), on the same rays and engines.
    if (has_vertex_normals(m.packed) &&
        default_geodesic_model(m.packed, "is not timed here").model ==
            GeodesicModel::kSmoothQuadratic) {
      for (const unsigned threads : {1u, 0u}) {
        auto q =
            make_cpu_walker(m.packed, Precision::kDouble, threads, GeodesicModel::kSmoothQuadratic);
        report.tracing.push_back(entry(
            threads == 1 ? "cpu-1thread-smooth-quadratic" : "cpu-all-threads-smooth-quadratic", m,
            threads == 1 ? 1 : all_threads, "double", rays.size(),
            time_walk(*q, rays, o.min_seconds)));
      }
      if (device) {
        auto qc = make_opencl_walker(m.packed, device->platform, device->device, Precision::kFloat,
                                     std::nullopt, GeodesicModel::kSmoothQuadratic);
        report.tracing.push_back(entry("opencl-smooth-quadratic", m, all_threads, "float",
                                       rays.size(), time_walk(*qc, rays, o.min_seconds)));
      }
      say(m.space + ": smooth-quadratic " + std::to_string(report.tracing.back().crossings_per_s) +
          " crossings/s (last engine)");
    }
    if (one_thread_out) *one_thread_out = std::move(t1);
    if (all_out) *all_out = std::move(wa);
  };

  auto memory_of = [&](const Mesh& m) {
    MemoryEntry e;
    e.space = m.space;
    e.tets = m.packed.tet_count();
    e.vertices = m.packed.vertex_count();
    const double t = static_cast<double>(e.tets);
    e.packed_bases = static_cast<double>(m.packed.bases.size() * sizeof(PackedBase)) / t;
    e.kernel_float_bases = static_cast<double>(m.packed.bases.size()) * 40.0 / t;  // sm_base<float>
    e.face_boundary = static_cast<double>(m.packed.face_boundary.size() * sizeof(int32_t)) / t;
    e.connectivity = static_cast<double>(m.packed.tets.size() * sizeof(Tet)) / t;
    e.vertex_data = static_cast<double>(e.vertices * (sizeof(Vec3) + sizeof(Vec4))) / t;
    e.locator = m.locator_bytes / t;
    e.float_walk = walk_footprint(m.packed, Precision::kFloat).total();
    e.double_walk = walk_footprint(m.packed, Precision::kDouble).total();
    e.float_compact_walk =
        walk_footprint(m.packed, Precision::kFloat, GeodesicModel::kFlat, WalkLayout::kCompact)
            .total();
    e.double_compact_walk =
        walk_footprint(m.packed, Precision::kDouble, GeodesicModel::kFlat, WalkLayout::kCompact)
            .total();
    if (has_vertex_normals(m.packed)) {
      e.float_smooth_walk =
          walk_footprint(m.packed, Precision::kFloat, GeodesicModel::kSmooth).total();
      e.double_smooth_walk =
          walk_footprint(m.packed, Precision::kDouble, GeodesicModel::kSmooth).total();
    }
    const size_t before = heap_bytes();
    {
      auto w = make_cpu_walker(m.packed, Precision::kDouble, 1);
      e.cpu_walker = static_cast<double>(heap_bytes() - std::min(heap_bytes(), before)) / t;
    }
    const size_t before_compact = heap_bytes();
    auto wk = make_cpu_walker(m.packed, Precision::kDouble, 1, GeodesicModel::kFlat, 0,
                              WalkLayout::kCompact);
    e.cpu_walker_compact =
        static_cast<double>(heap_bytes() - std::min(heap_bytes(), before_compact)) / t;
    return e;
  };

  // ---- Black hole: tracing, and odeint at the mesh tracer's accuracy ----
  {
    auto m = make_mesh("blackhole", o.quick ? 3.5 : 1.25);
    say("blackhole: " + std::to_string(m->packed.tet_count()) + " tets");
    const Camera camera(m->packed, *m->locator, camera_for("blackhole", cam_w, cam_h));
    std::vector<RayStart> rays = tiled_rays(camera);
    Timed t1;
    trace_engines(*m, rays, &t1, nullptr, nullptr);
    report.memory.push_back(memory_of(*m));

    // The accuracy the mesh tracer reaches on these rays, against the exact reference.
    const ref::RadialSpace radial = radial_reference("blackhole");
    const Vec3 eye = camera_for("blackhole", cam_w, cam_h).eye;
    const size_t sample = o.quick ? 300 : 2000;
    const size_t stride = std::max<size_t>(1, rays.size() / sample);
    std::vector<size_t> picked;
    std::vector<Vec3> dirs;
    std::vector<ref::ExitResult> exact;
    std::vector<double> mesh_err;
    double sample_crossings = 0;
    for (size_t n = 0; n < rays.size(); n += stride) {
      const RayHit& h = t1.hits[n];
      const Vec3 d = chart_direction(m->packed, rays[n]);
      const ref::ExitResult e = ref::exact_exit(radial, eye, d);
      if (h.status != RayStatus::kBoundary || h.boundary_id != static_cast<int32_t>(e.boundary))
        continue;
      picked.push_back(n);
      dirs.push_back(d);
      exact.push_back(e);
      mesh_err.push_back(ref::angle_between(chart_point(m->packed, h.base, h.position), e.point));
      sample_crossings += h.crossings;
    }
    const double mesh_median = median(mesh_err);
    for (TracingEntry& e : report.tracing)
      if (e.space == "blackhole") e.median_error = mesh_median;

    // Objects (docs/scenes.md): the same rays among 0, 10 and 1000 balls, and among the 10 balls
    // as icosphere meshes (12,800 triangles), flat walk, in this run. The four are timed in turn,
    // three rounds, each keeping its fastest: on a shared machine a change of load between one
    // row and the next would otherwise read as the objects' cost.
    for (const bool opencl : {false, true}) {
      if (opencl && !device) continue;
      constexpr int kRows = 4;
      const int counts[kRows] = {0, 10, 1000, 10};
      const bool as_meshes[kRows] = {false, false, false, true};
      std::unique_ptr<Walker> walkers[kRows];
      size_t entries[kRows] = {};
      for (int c = 0; c < kRows; ++c) {
        walkers[c] = opencl ? make_opencl_walker(m->packed, device->platform, device->device,
                                                 Precision::kFloat)
                            : make_cpu_walker(m->packed, Precision::kDouble, 1);
        const auto index = std::make_shared<const ObjectIndex>(index_objects(
            m->packed, as_meshes[c] ? bench_mesh_balls(counts[c]) : bench_balls(counts[c])));
        entries[c] = index->tet_objects.size();
        walkers[c]->set_objects(index);
      }
      Timed best[kRows];
      for (int round = 0; round < 3; ++round)
        for (int c = 0; c < kRows; ++c) {
          Timed t = time_walk(*walkers[c], rays, o.min_seconds);
          if (round == 0 || t.seconds < best[c].seconds) best[c] = std::move(t);
        }
      for (int c = 0; c < kRows; ++c) {
        const std::string engine = std::string(opencl ? "opencl" : "cpu-1thread") + "-" +
                                   std::to_string(counts[c]) +
                                   (as_meshes[c] ? "-mesh-objects" : "-objects");
        report.tracing.push_back(entry(engine, *m, opencl ? all_threads : 1,
                                       opencl ? "float" : "double", rays.size(), best[c]));
        say("blackhole: " + engine + " " + std::to_string(report.tracing.back().rays_per_s) +
            " rays/s (" + std::to_string(entries[c]) + " tet entries)");
      }
    }
    // The loosest odeint tolerance whose median error is no worse than the mesh's.
    double matched = 1e-12, matched_err = 0;
    // Half-decade steps from 1e-1: the mesh tracer's error (1e-2 rad) is reached at loose
    // tolerances already, where each factor changes odeint's cost noticeably.
    for (double tol = 1e-1; tol >= 1e-12; tol /= std::sqrt(10.0)) {
      ref::OdeOptions oo;
      oo.abs_tolerance = oo.rel_tolerance = tol;
      std::vector<double> err;
      for (size_t k = 0; k < picked.size(); ++k) {
        const ref::ExitResult r = ref::odeint_exit(radial, eye, dirs[k], oo);
        err.push_back(r.boundary == exact[k].boundary ? ref::angle_between(r.point, exact[k].point)
                                                      : M_PI);
      }
      matched_err = median(err);
      if (matched_err <= mesh_median) {
        matched = tol;
        break;
      }
    }
    ref::OdeOptions oo;
    oo.abs_tolerance = oo.rel_tolerance = matched;
    double total = 0;
    int passes = 0;
    int64_t steps = 0;
    do {
      steps = 0;
      const auto t0 = Clock::now();
      for (size_t k = 0; k < picked.size(); ++k)
        steps += ref::odeint_exit(radial, eye, dirs[k], oo).steps;
      total += since(t0);
      ++passes;
    } while (total < o.min_seconds && passes < 50);
    TracingEntry e;
    e.engine = "odeint";
    e.space = "blackhole";
    e.tets = m->packed.tet_count();
    e.threads = 1;
    e.precision = "double";
    e.rays = picked.size();
    e.crossings = sample_crossings;
    e.seconds = total / passes;
    e.rays_per_s = static_cast<double>(picked.size()) / e.seconds;
    // Per crossing of the mesh tracer on the same rays: the cost of the same stretch of geodesic.
    e.crossings_per_s = sample_crossings / e.seconds;
    e.ns_per_crossing = sample_crossings > 0 ? 1e9 * e.seconds / sample_crossings : 0;
    e.median_error = matched_err;
    e.tolerance = matched;
    e.steps_per_ray =
        picked.empty() ? 0 : static_cast<double>(steps) / static_cast<double>(picked.size());
    report.tracing.push_back(e);
    say("blackhole: odeint at tolerance " + std::to_string(matched) + ", " +
        std::to_string(e.rays_per_s) + " rays/s");
  }

  // ---- Wormhole (~100k tets): tracing and the 1080p frame ----
  {
    // Generated in TetGen's order for the ablation's baseline, then renumbered as generate does.
    const double edge = o.quick ? 3.0 : 1.7;
    const GenerateResult tetgen_order =
        generate_at_edge("wormhole", edge, /*run_checks=*/false, /*reorder_for_locality=*/false);
    GenerateResult morton_order = tetgen_order;
    reorder_tets_for_locality(morton_order.mesh);
    auto m = make_mesh("wormhole", edge, &morton_order);
    say("wormhole: " + std::to_string(m->packed.tet_count()) + " tets");
    const Camera camera(m->packed, *m->locator, camera_for("wormhole", cam_w, cam_h));
    std::vector<RayStart> rays = tiled_rays(camera);
    std::unique_ptr<Walker> all, cl;
    trace_engines(*m, rays, nullptr, &all, &cl);
    report.memory.push_back(memory_of(*m));

    // Ablation: each locality change against the configuration without it, in this run.
    {
      auto base = make_mesh("wormhole", edge, &tetgen_order);
      const Camera base_camera(base->packed, *base->locator, camera_for("wormhole", cam_w, cam_h));
      const std::vector<RayStart> base_scan = base_camera.all_rays();
      const std::vector<RayStart> morton_scan = camera.all_rays();
      auto rate = [&](const PackedMesh& packed, const std::vector<RayStart>& r, bool opencl) {
        std::unique_ptr<Walker> w =
            opencl ? make_opencl_walker(packed, device->platform, device->device, Precision::kFloat)
                   : make_cpu_walker(packed, Precision::kDouble, 1);
        const Timed t = time_walk(*w, r, o.min_seconds);
        return t.crossings / t.seconds;
      };
      for (bool opencl : {false, true}) {
        if (opencl && !device) continue;
        const std::string engine = opencl ? "opencl" : "cpu-1thread";
        const double scan_tetgen = rate(base->packed, base_scan, opencl);
        const double scan_morton = rate(m->packed, morton_scan, opencl);
        const double tiled_morton = rate(m->packed, rays, opencl);
        report.ablation.push_back({"tets in Morton order (scanline rays)", engine, scan_tetgen,
                                   scan_morton, scan_morton / scan_tetgen});
        report.ablation.push_back({"rays in 8x8 tiles (Morton tets)", engine, scan_morton,
                                   tiled_morton, tiled_morton / scan_morton});
        report.ablation.push_back({"both (TetGen order, scanline = before)", engine, scan_tetgen,
                                   tiled_morton, tiled_morton / scan_tetgen});
        say("wormhole ablation (" + engine + "): " + std::to_string(scan_tetgen) + " -> " +
            std::to_string(scan_morton) + " -> " + std::to_string(tiled_morton) + " crossings/s");
      }
      // Rays in flight (interleaved walks) against one ray at a time, per engine and geodesic
      // model, on the production configuration: 1, 2, 4 and 8 per CPU thread
      // (kDefaultCpuRaysInFlight shipped) and per OpenCL work-item (sm_walk_rays_lanes). The four
      // of a row are timed in turn over three rounds, each keeping its fastest, as the object
      // rows are: on a shared machine a change of load between one configuration and the next
      // would otherwise read as the change's gain.
      struct LanesEngine {
        std::string name;
        bool opencl;
        unsigned threads;
        GeodesicModel model;
      };
      std::vector<LanesEngine> lanes_engines = {
          {"cpu-1thread", false, 1, GeodesicModel::kFlat},
          {"cpu-all-threads", false, 0, GeodesicModel::kFlat},
          {"cpu-1thread-smooth", false, 1, GeodesicModel::kSmooth}};
      if (device) {
        lanes_engines.push_back({"opencl", true, 0, GeodesicModel::kFlat});
        lanes_engines.push_back({"opencl-smooth", true, 0, GeodesicModel::kSmooth});
      }
      for (const LanesEngine& le : lanes_engines) {
        if (le.model != GeodesicModel::kFlat && !has_vertex_normals(m->packed)) continue;
        const int lanes[4] = {1, 2, 4, 8};
        std::unique_ptr<Walker> walkers[4];
        for (int k = 0; k < 4; ++k)
          walkers[k] = le.opencl
                           ? make_opencl_walker(m->packed, device->platform, device->device,
                                                Precision::kFloat, std::nullopt, le.model, lanes[k])
                           : make_cpu_walker(m->packed, Precision::kDouble, le.threads, le.model,
                                             lanes[k], WalkLayout::kBases, CpuSimd::kOff);
        double best[4] = {};
        for (int round = 0; round < 3; ++round)
          for (int k = 0; k < 4; ++k) {
            const Timed t = time_walk(*walkers[k], rays, o.min_seconds);
            best[k] = std::max(best[k], t.crossings / t.seconds);
          }
        const std::string per = le.opencl ? " per work-item (vs 1)" : " per thread (vs 1)";
        for (int k = 1; k < 4; ++k) {
          report.ablation.push_back({std::to_string(lanes[k]) + " rays in flight" + per, le.name,
                                     best[0], best[k], best[k] / best[0]});
          say("wormhole: " + le.name + " " + std::to_string(lanes[k]) + " rays in flight " +
              std::to_string(best[k] / best[0]) + "x");
        }
      }
      // The compact layout against the bases records, both timed in turn over three rounds
      // (each keeping its fastest), so that the load of a shared machine falls on both.
      for (const unsigned threads : {1u, 0u}) {
        std::unique_ptr<Walker> layouts[2] = {
            make_cpu_walker(m->packed, Precision::kDouble, threads, GeodesicModel::kFlat, 0,
                            WalkLayout::kBases, CpuSimd::kOff),
            make_cpu_walker(m->packed, Precision::kDouble, threads, GeodesicModel::kFlat, 0,
                            WalkLayout::kCompact)};
        double best[2] = {};
        for (int round = 0; round < 3; ++round)
          for (int k = 0; k < 2; ++k) {
            const Timed t = time_walk(*layouts[k], rays, o.min_seconds);
            best[k] = std::max(best[k], t.crossings / t.seconds);
          }
        const std::string engine = threads == 1 ? "cpu-1thread" : "cpu-all-threads";
        report.ablation.push_back(
            {"compact layout (vs bases, double)", engine, best[0], best[1], best[1] / best[0]});
        say("wormhole: " + engine + " compact layout " + std::to_string(best[1] / best[0]) + "x");
      }
      // The SIMD lane groups (walk_lanes.h at the CPU's widest target) against the scalar walk
      // with its default rays in flight, both on the bases records, timed in turn over three
      // rounds as above; only where the CPU has a target (the walker's description says which).
      for (const unsigned threads : {1u, 0u}) {
        std::unique_ptr<Walker> simd[2] = {
            make_cpu_walker(m->packed, Precision::kDouble, threads, GeodesicModel::kFlat, 0,
                            WalkLayout::kBases, CpuSimd::kOff),
            make_cpu_walker(m->packed, Precision::kDouble, threads)};
        const std::string description = simd[1]->description();
        const size_t at = description.find("SIMD lanes: ");
        if (at == std::string::npos) break;
        const std::string target = description.substr(at + 12, description.find(')', at) - at - 12);
        double best[2] = {};
        for (int round = 0; round < 3; ++round)
          for (int k = 0; k < 2; ++k) {
            const Timed t = time_walk(*simd[k], rays, o.min_seconds);
            best[k] = std::max(best[k], t.crossings / t.seconds);
          }
        const std::string engine = threads == 1 ? "cpu-1thread" : "cpu-all-threads";
        report.ablation.push_back({"SIMD lanes, " + target + " (vs scalar, " +
                                       std::to_string(kDefaultCpuRaysInFlight) + " rays in flight)",
                                   engine, best[0], best[1], best[1] / best[0]});
        say("wormhole: " + engine + " SIMD lanes " + std::to_string(best[1] / best[0]) + "x");
      }
      // The same on the OpenCL device in float: sm_walk_rays_compact (one ray per work-item)
      // against sm_walk_rays on the bases records (one ray per work-item too, the flat default).
      if (device) {
        std::unique_ptr<Walker> layouts[2] = {
            make_opencl_walker(m->packed, device->platform, device->device, Precision::kFloat,
                               std::nullopt, GeodesicModel::kFlat, 1),
            make_opencl_walker(m->packed, device->platform, device->device, Precision::kFloat,
                               std::nullopt, GeodesicModel::kFlat, 1, WalkLayout::kCompact)};
        double best[2] = {};
        for (int round = 0; round < 3; ++round)
          for (int k = 0; k < 2; ++k) {
            const Timed t = time_walk(*layouts[k], rays, o.min_seconds);
            best[k] = std::max(best[k], t.crossings / t.seconds);
          }
        report.ablation.push_back(
            {"compact layout (vs bases, float)", "opencl", best[0], best[1], best[1] / best[0]});
        say("wormhole: opencl compact layout " + std::to_string(best[1] / best[0]) + "x");
      }
      // PoCL's work-group size against the driver's own choice (the shipped default is
      // kDefaultWorkGroupSize), on the production configuration.
      if (device) {
        auto cl_rate = [&](size_t local) {
          auto w = make_opencl_walker(m->packed, device->platform, device->device,
                                      Precision::kFloat, local);
          const Timed t = time_walk(*w, rays, o.min_seconds);
          return t.crossings / t.seconds;
        };
        const double driver = cl_rate(0);
        for (size_t local : {size_t{1}, size_t{8}, size_t{64}}) {
          const double r = cl_rate(local);
          report.ablation.push_back(
              {"OpenCL work-group size " + std::to_string(local) + " (vs the driver's choice)",
               "opencl", driver, r, r / driver});
        }
      }
    }
    const int fw = o.quick ? 480 : 1920, fh = o.quick ? 270 : 1080;
    for (auto* w : {all.get(), cl.get()}) {
      if (!w) continue;
      FrameEntry f;
      f.engine = w == all.get() ? "cpu-all-threads" : "opencl";
      f.space = "wormhole";
      f.tets = m->packed.tet_count();
      f.width = fw;
      f.height = fh;
      // trace_frame makes the rays chunk by chunk as it walks them, so the frame is timed whole.
      const auto t0 = Clock::now();
      const Camera frame(m->packed, *m->locator, camera_for("wormhole", fw, fh));
      f.ray_setup_seconds = since(t0);
      const auto t1 = Clock::now();
      FrameOptions fo;
      fo.max_steps = kMaxSteps;
      const std::vector<RayHit> hits = trace_frame(frame, *w, fo);
      f.walk_seconds = since(t1);
      // The rest of a render (spacetrace render's path): shading, then the PNG.
      const auto t2 = Clock::now();
      const RgbImage image = shade_samples(m->packed, hits, fw, fh, 1, ShadeSpec{});
      f.shade_seconds = since(t2);
      const std::string png = (std::filesystem::temp_directory_path() /
                               ("spacemesh_bench_frame_" + std::to_string(::getpid()) + ".png"))
                                  .string();
      const auto t3 = Clock::now();
      write_png(image, png);
      f.png_seconds = since(t3);
      std::error_code removed;
      std::filesystem::remove(png, removed);
      f.total_seconds = f.ray_setup_seconds + f.walk_seconds + f.shade_seconds + f.png_seconds;
      report.frames.push_back(f);
      say("wormhole: " + std::to_string(fw) + "x" + std::to_string(fh) + " frame on " + f.engine +
          " in " + std::to_string(f.total_seconds) + " s");
    }
  }

  // ---- Meshing: TetGen vs spacemesh's overhead ----
  std::vector<double> edges =
      o.quick ? std::vector<double>{5.0, 3.5} : std::vector<double>{3.5, 1.25};
  if (o.meshing_1m) edges.push_back(0.6);
  const std::string vtu = (std::filesystem::temp_directory_path() /
                           ("spacemesh_bench_" + std::to_string(::getpid()) + ".vtu"))
                              .string();
  for (double edge : edges) {
    MeshingEntry e;
    e.space = "blackhole";
    e.parameter = edge;
    GenerateResult r = generate_at_edge("blackhole", edge, /*run_checks=*/true);
    e.tets = r.mesh.tet_count();
    e.tetgen_seconds = r.tetgen_seconds;
    e.lift_refine_seconds = r.overhead_seconds;
    e.check_seconds = r.checks.seconds;
    auto t0 = Clock::now();
    const PackedMesh packed = pack_bases(r.mesh);
    e.bases_seconds = since(t0);
    t0 = Clock::now();
    write_vtu(r.mesh, vtu);
    e.vtu_seconds = since(t0);
    e.overhead_seconds = e.lift_refine_seconds + e.check_seconds + e.bases_seconds + e.vtu_seconds;
    e.overhead_ratio = e.tetgen_seconds > 0 ? e.overhead_seconds / e.tetgen_seconds : 0;
    // check throughput on its own, outside generate.
    t0 = Clock::now();
    const CheckReport checks = check_mesh(r.mesh);
    const double check_s = since(t0);
    e.check_tets_per_s = static_cast<double>(e.tets) / check_s;
    report.meshing.push_back(e);
    say("meshing: " + std::to_string(e.tets) + " tets, TetGen " + std::to_string(e.tetgen_seconds) +
        " s, overhead " + std::to_string(e.overhead_seconds) + " s" +
        (checks.passed() ? "" : " (checks FAILED)"));
  }
  std::error_code ignored;
  std::filesystem::remove(vtu, ignored);

  // ---- Ratios and targets ----
  auto find = [&](const std::string& engine, const std::string& space) -> const TracingEntry* {
    for (const TracingEntry& e : report.tracing)
      if (e.engine == engine && e.space == space) return &e;
    return nullptr;
  };
  const TracingEntry* w1 = find("cpu-1thread", "wormhole");
  const TracingEntry* wa = find("cpu-all-threads", "wormhole");
  const TracingEntry* wc = find("opencl", "wormhole");
  const TracingEntry* b1 = find("cpu-1thread", "blackhole");
  const TracingEntry* bo = find("odeint", "blackhole");
  if (w1 && wa) report.all_threads_vs_1thread = wa->crossings_per_s / w1->crossings_per_s;
  if (w1 && wc) report.opencl_vs_1thread = wc->crossings_per_s / w1->crossings_per_s;
  if (b1 && bo) report.mesh_vs_odeint = b1->rays_per_s / bo->rays_per_s;
  if (wc) {
    report.targets.push_back(
        {"OpenCL crossings/s (wormhole)", wc->crossings_per_s, 1e8, wc->crossings_per_s >= 1e8});
    report.targets.push_back({"OpenCL / 1-thread reference", report.opencl_vs_1thread, 3.0,
                              report.opencl_vs_1thread >= 3.0});
  }
  for (const char* space : {"blackhole", "wormhole"})
    for (const char* engine : {"cpu-1thread", "cpu-all-threads", "opencl"}) {
      const TracingEntry* flat = find(engine, space);
      if (!flat) continue;
      for (const char* model : {"smooth", "smooth-quadratic"}) {
        const TracingEntry* smooth = find(std::string(engine) + "-" + model, space);
        if (!smooth) continue;
        const double ratio = smooth->crossings_per_s / flat->crossings_per_s;
        report.targets.push_back(
            {std::string(model) + " / flat crossings/s (" + engine + ", " + space + ")", ratio, 0.6,
             ratio >= 0.6});
      }
    }
  for (const char* engine : {"cpu-1thread", "opencl"}) {
    const TracingEntry* none = find(std::string(engine) + "-0-objects", "blackhole");
    const TracingEntry* many = find(std::string(engine) + "-1000-objects", "blackhole");
    if (!none || !many) continue;
    const double ratio = many->rays_per_s / none->rays_per_s;
    report.targets.push_back(
        {std::string("rays/s with 1000 objects / with none (") + engine + ", blackhole)", ratio,
         0.8, ratio >= 0.8});
    // The ring of ten balls as meshes against no objects: a mesh object should cost little more
    // than the analytic ball it stands for (the same 0.8 as a thousand balls).
    if (const TracingEntry* meshes = find(std::string(engine) + "-10-mesh-objects", "blackhole")) {
      const double mesh_ratio = meshes->rays_per_s / none->rays_per_s;
      report.targets.push_back({std::string("rays/s with 10 icosphere meshes (12,800 triangles) / "
                                            "with none (") +
                                    engine + ", blackhole)",
                                mesh_ratio, 0.8, mesh_ratio >= 0.8});
    }
  }
  for (const FrameEntry& f : report.frames)
    if (f.engine == "opencl" || !wc)
      report.targets.push_back({"frame seconds (" + f.engine + ", " + std::to_string(f.width) +
                                    "x" + std::to_string(f.height) + ")",
                                f.total_seconds, 1.0, f.total_seconds <= 1.0});
  for (const MemoryEntry& m : report.memory) {
    report.targets.push_back(
        {"float walk bytes/tet (" + m.space + ")", m.float_walk, 128, m.float_walk <= 128});
    report.targets.push_back(
        {"double walk bytes/tet (" + m.space + ")", m.double_walk, 256, m.double_walk <= 256});
    report.targets.push_back({"double walk bytes/tet, compact layout (" + m.space + ")",
                              m.double_compact_walk, 256, m.double_compact_walk <= 256});
    // What the OpenCL walker (or the float CPU build) reads with --layout compact.
    report.targets.push_back({"float walk bytes/tet, compact layout (" + m.space + ")",
                              m.float_compact_walk, 128, m.float_compact_walk <= 128});
  }
  for (const MeshingEntry& e : report.meshing) {
    report.targets.push_back({"meshing overhead / TetGen (" + std::to_string(e.tets) + " tets)",
                              e.overhead_ratio, 0.5, e.overhead_ratio <= 0.5});
    report.targets.push_back({"check tets/s (" + std::to_string(e.tets) + " tets)",
                              e.check_tets_per_s, 2e6, e.check_tets_per_s >= 2e6});
  }
  return report;
}

namespace {
std::string g(double v, int digits = 3) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
}  // namespace

std::string speed_markdown(const SpeedReport& r) {
  std::ostringstream md;
  md << "Machine: " << r.machine
     << ". OpenCL: " << (r.opencl_device.empty() ? "none" : r.opencl_device)
     << ".\n\n### Tracing\n\n";
  md << "| engine | space | tets | threads | precision | rays | rays/s | crossings/s | ns/crossing "
        "| median error (rad) | odeint tolerance | odeint steps/ray |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TracingEntry& e : r.tracing)
    md << "| " << e.engine << " | " << e.space << " | " << e.tets << " | " << e.threads << " | "
       << e.precision << " | " << e.rays << " | " << g(e.rays_per_s) << " | "
       << g(e.crossings_per_s) << " | " << g(e.ns_per_crossing) << " | "
       << (e.median_error >= 0 ? g(e.median_error) : "") << " | "
       << (e.tolerance > 0 ? g(e.tolerance) : "") << " | "
       << (e.steps_per_ray > 0 ? g(e.steps_per_ray) : "") << " |\n";
  md << "\nRatios in this run: OpenCL / 1-thread " << g(r.opencl_vs_1thread)
     << "x, all threads / 1 thread " << g(r.all_threads_vs_1thread)
     << "x (wormhole crossings/s); mesh tracer (1 thread) / odeint at equal median error "
     << g(r.mesh_vs_odeint) << "x (black hole rays/s).\n\n### Frame\n\n";
  md << "| engine | space | tets | size | camera setup (s) | rays + walk (s) | shading (s) | PNG "
        "(s) | total (s) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const FrameEntry& f : r.frames)
    md << "| " << f.engine << " | " << f.space << " | " << f.tets << " | " << f.width << "x"
       << f.height << " | " << g(f.ray_setup_seconds) << " | " << g(f.walk_seconds) << " | "
       << g(f.shade_seconds) << " | " << g(f.png_seconds) << " | " << g(f.total_seconds) << " |\n";
  md << "\n### Memory (bytes per tet)\n\n";
  md << "| space | tets | packed bases (double) | float bases (OpenCL / float walker) | face "
        "boundary "
        "| tets | vertex data | point locator | CPU walker copy | CPU walker copy, compact | float "
        "walk reads | double walk reads | float compact walk reads | double compact walk reads | "
        "float smooth walk reads | double smooth walk reads "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MemoryEntry& m : r.memory)
    md << "| " << m.space << " | " << m.tets << " | " << g(m.packed_bases) << " | "
       << g(m.kernel_float_bases) << " | " << g(m.face_boundary) << " | " << g(m.connectivity)
       << " | " << g(m.vertex_data) << " | " << g(m.locator) << " | " << g(m.cpu_walker) << " | "
       << g(m.cpu_walker_compact) << " | " << g(m.float_walk) << " | " << g(m.double_walk) << " | "
       << g(m.float_compact_walk) << " | " << g(m.double_compact_walk) << " | "
       << g(m.float_smooth_walk) << " | " << g(m.double_smooth_walk) << " |\n";
  md << "\n### Meshing (black hole)\n\n";
  md << "| max_edge | tets | TetGen (s) | lift+refine (s) | checks (s) | bases (s) | .vtu (s) | "
        "overhead (s) | overhead / TetGen | check tets/s "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MeshingEntry& e : r.meshing)
    md << "| " << e.parameter << " | " << e.tets << " | " << g(e.tetgen_seconds) << " | "
       << g(e.lift_refine_seconds) << " | " << g(e.check_seconds) << " | " << g(e.bases_seconds)
       << " | " << g(e.vtu_seconds) << " | " << g(e.overhead_seconds) << " | "
       << g(e.overhead_ratio) << " | " << g(e.check_tets_per_s) << " |\n";
  if (!r.ablation.empty()) {
    md << "\n### Optimisations, each against its baseline in this run (wormhole, 480x270 rays)\n\n";
    md << "| change | engine | before (crossings/s) | after (crossings/s) | gain "
          "|\n|---|---|---|---|---|\n";
    for (const AblationEntry& a : r.ablation)
      md << "| " << a.change << " | " << a.engine << " | " << g(a.before_crossings_per_s) << " | "
         << g(a.after_crossings_per_s) << " | " << g(a.gain) << "x |\n";
  }
  md << "\n### Targets (reported, not enforced)\n\n| target | value | goal | met "
        "|\n|---|---|---|---|\n";
  for (const Target& t : r.targets)
    md << "| " << t.name << " | " << g(t.value) << " | " << g(t.goal) << " | "
       << (t.met ? "yes" : "no") << " |\n";
  return md.str();
}

std::string speed_json(const SpeedReport& r) {
  nlohmann::json j;
  j["machine"] = r.machine;
  j["opencl_device"] = r.opencl_device;
  j["tracing"] = nlohmann::json::array();
  for (const TracingEntry& e : r.tracing) {
    nlohmann::json t{{"engine", e.engine},
                     {"space", e.space},
                     {"tets", e.tets},
                     {"threads", e.threads},
                     {"precision", e.precision},
                     {"rays", e.rays},
                     {"rays_per_s", e.rays_per_s},
                     {"crossings_per_s", e.crossings_per_s},
                     {"ns_per_crossing", e.ns_per_crossing},
                     {"seconds_per_pass", e.seconds}};
    if (e.median_error >= 0) t["median_error_rad"] = e.median_error;
    if (e.tolerance > 0) t["tolerance"] = e.tolerance;
    if (e.steps_per_ray > 0) t["steps_per_ray"] = e.steps_per_ray;
    j["tracing"].push_back(t);
  }
  j["frames"] = nlohmann::json::array();
  for (const FrameEntry& f : r.frames)
    j["frames"].push_back({{"engine", f.engine},
                           {"space", f.space},
                           {"tets", f.tets},
                           {"width", f.width},
                           {"height", f.height},
                           {"ray_setup_seconds", f.ray_setup_seconds},
                           {"walk_seconds", f.walk_seconds},
                           {"shade_seconds", f.shade_seconds},
                           {"png_seconds", f.png_seconds},
                           {"seconds", f.total_seconds}});
  j["memory"] = nlohmann::json::array();
  for (const MemoryEntry& m : r.memory)
    j["memory"].push_back({{"space", m.space},
                           {"tets", m.tets},
                           {"vertices", m.vertices},
                           {"packed_bases_bytes_per_tet", m.packed_bases},
                           {"float_bases_bytes_per_tet", m.kernel_float_bases},
                           {"face_boundary_bytes_per_tet", m.face_boundary},
                           {"tets_bytes_per_tet", m.connectivity},
                           {"vertex_data_bytes_per_tet", m.vertex_data},
                           {"locator_bytes_per_tet", m.locator},
                           {"cpu_walker_bytes_per_tet", m.cpu_walker},
                           {"float_walk_bytes_per_tet", m.float_walk},
                           {"double_walk_bytes_per_tet", m.double_walk},
                           {"cpu_walker_compact_bytes_per_tet", m.cpu_walker_compact},
                           {"float_compact_walk_bytes_per_tet", m.float_compact_walk},
                           {"double_compact_walk_bytes_per_tet", m.double_compact_walk},
                           {"float_smooth_walk_bytes_per_tet", m.float_smooth_walk},
                           {"double_smooth_walk_bytes_per_tet", m.double_smooth_walk}});
  j["meshing"] = nlohmann::json::array();
  for (const MeshingEntry& e : r.meshing)
    j["meshing"].push_back({{"space", e.space},
                            {"max_edge", e.parameter},
                            {"tets", e.tets},
                            {"tetgen_seconds", e.tetgen_seconds},
                            {"lift_refine_seconds", e.lift_refine_seconds},
                            {"check_seconds", e.check_seconds},
                            {"bases_seconds", e.bases_seconds},
                            {"vtu_seconds", e.vtu_seconds},
                            {"overhead_seconds", e.overhead_seconds},
                            {"overhead_ratio", e.overhead_ratio},
                            {"check_tets_per_s", e.check_tets_per_s}});
  j["ablation"] = nlohmann::json::array();
  for (const AblationEntry& a : r.ablation)
    j["ablation"].push_back({{"change", a.change},
                             {"engine", a.engine},
                             {"before_crossings_per_s", a.before_crossings_per_s},
                             {"after_crossings_per_s", a.after_crossings_per_s},
                             {"gain", a.gain}});
  j["ratios"] = {{"opencl_vs_1thread", r.opencl_vs_1thread},
                 {"all_threads_vs_1thread", r.all_threads_vs_1thread},
                 {"mesh_1thread_vs_odeint_rays", r.mesh_vs_odeint}};
  j["targets"] = nlohmann::json::array();
  for (const Target& t : r.targets)
    j["targets"].push_back(
        {{"name", t.name}, {"value", t.value}, {"goal", t.goal}, {"met", t.met}});
  return j.dump(2) + "\n";
}

}  // namespace spacemesh::bench
