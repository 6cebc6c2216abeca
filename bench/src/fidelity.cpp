// The fidelity study: seeded rays, exact exits by quadrature, mesh exits from the walk kernel on
// the CPU (double, float) and OpenCL (float), compared per resolution.
#include "spacemesh/bench/fidelity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bench_internal.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/connection.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/parallel.h"
#include "spacemesh/util/timing.h"

namespace spacemesh::bench {

namespace ref = spacemesh::reference;

namespace {

// A series the registry (meshing's space table) states for a space, or an error naming it.
std::vector<double> registered_series(const std::string& space, const char* kind,
                                      std::vector<double> FidelityDefaults::*series) {
  std::vector<double> values = space_info(space).fidelity.*series;
  if (values.empty())
    throw std::invalid_argument("fidelity: no " + std::string(kind) + " series for '" + space +
                                "'");
  return values;
}

}  // namespace

std::vector<std::string> default_fidelity_spaces() {
  return spaces_with_radial_reference();
}

std::vector<double> default_uniform_series(const std::string& space) {
  return registered_series(space, "default", &FidelityDefaults::uniform_max_edges);
}

std::vector<double> default_tolerance_series(const std::string& space) {
  return registered_series(space, "default", &FidelityDefaults::tolerances);
}

std::vector<double> quick_uniform_series(const std::string& space) {
  return registered_series(space, "quick", &FidelityDefaults::quick_uniform_max_edges);
}

const std::vector<FidelityEngine>& fidelity_model_engines() {
  static const std::vector<FidelityEngine> engines{
      {"cpu-double", "flat", "affine", false},
      {"flat-smooth-launch", "flat", "smooth", false},
      {"smooth", "smooth", "smooth", false},
      {"smooth-unlifted", "smooth-unlifted", "smooth", false},
      {"smooth-quadratic", "smooth-quadratic", "smooth", false},
      {"smooth-estimated-normals", "smooth", "smooth", true},
      // Chart-linear launch: the connection kernel reads the direction as a chart velocity.
      {"connection", "connection", "affine", false},
  };
  return engines;
}

namespace {

// A ray in the reference's areal chart (start, direction) and the same ray in the mesh chart.
struct StudyRay {
  Vec3 start, direction;
  Vec3 chart_start, chart_direction;
  bool near = false;
};

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 1e-3) return {v[0] / l, v[1] / l, v[2] / l};
  }
}

// Uniform rays start in the middle of the shell (away from both polyhedral boundaries, which
// sit inside the exact spheres) in uniform directions. Near rays start further out and aim
// inward with angular momentum L = r_in (1 + delta), |delta| <= 0.1: half graze past the inner
// sphere (for the black hole: turn just above the horizon), half hit it at a grazing angle.
std::vector<StudyRay> study_rays(const ref::RadialSpace& s, const ref::ChartMap& chart, int count,
                                 double near_fraction, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double span = s.r_out - s.r_in;
  std::vector<StudyRay> rays;
  const int near_count = static_cast<int>(std::lround(near_fraction * count));
  for (int n = 0; n < count; ++n) {
    StudyRay ray;
    if (n >= count - near_count && s.r_in > 0) {
      const double r0 = s.r_in + span * (0.35 + 0.5 * u(rng));
      const double L = s.r_in * (1.0 + 0.2 * (u(rng) - 0.5));
      const Vec3 e1 = random_unit(rng);
      Vec3 t = random_unit(rng);
      const double d = t[0] * e1[0] + t[1] * e1[1] + t[2] * e1[2];
      for (int i = 0; i < 3; ++i) t[i] -= d * e1[i];
      const double tn = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      // Metric angle alpha with sin(alpha) = L / r0, inward: chart components v_r =
      // cos(alpha) / sqrt(A), v_t = sin(alpha).
      const double sin_a = L / r0, cos_a = -std::sqrt(1 - sin_a * sin_a);
      const double vr = cos_a * std::sqrt(s.profile.inverse_metric_a(r0));
      for (int i = 0; i < 3; ++i) {
        ray.start[i] = r0 * e1[i];
        ray.direction[i] = vr * e1[i] + sin_a * t[i] / tn;
      }
      ray.near = true;
    } else {
      const double r0 = s.r_in + span * (0.2 + 0.6 * u(rng));
      const Vec3 e = random_unit(rng);
      ray.start = {r0 * e[0], r0 * e[1], r0 * e[2]};
      ray.direction = random_unit(rng);
    }
    ray.chart_start = chart.chart_point(ray.start);
    ray.chart_direction = chart.chart_direction(ray.start, ray.direction);
    rays.push_back(ray);
  }
  return rays;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  // Nearest rank.
  const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

// The chart vector whose smooth R^4 image is closest to the mesh ray's first R^4 direction D:
// the least-squares v = g^-1 J^T D with J = [I; f' rhat^T] and g^-1 = I - f'^2/(1+f'^2) rhat
// rhat^T. Exact geodesics from it measure the walk's propagation error alone, without the O(h)
// error of turning the chart direction into a direction in the start tet.
Vec3 matched_chart_direction(const ref::RadialProfile& profile, const PackedMesh& packed,
                             const Vec3& start, const RayStart& ray) {
  const Vec4 D = tangent_direction(packed, ray.base, ray.direction).embedding;
  const double r = std::sqrt(start[0] * start[0] + start[1] * start[1] + start[2] * start[2]);
  const Vec3 rhat{start[0] / r, start[1] / r, start[2] / r};
  const double fp = profile.df(r);
  const double w = std::isfinite(fp) ? fp : 0.0;
  Vec3 jt{D[0] + rhat[0] * w * D[3], D[1] + rhat[1] * w * D[3], D[2] + rhat[2] * w * D[3]};
  const double c = w * w / (1 + w * w);
  const double dr = jt[0] * rhat[0] + jt[1] * rhat[1] + jt[2] * rhat[2];
  return {jt[0] - c * dr * rhat[0], jt[1] - c * dr * rhat[1], jt[2] - c * dr * rhat[2]};
}

// `chart` places the reference's true spheres in the mesh chart, for the exits moved onto them.
ErrorStats compare(const PackedMesh& packed, const std::vector<StudyRay>& rays,
                   const std::vector<ref::ExitResult>& exact,
                   const std::vector<std::optional<RayStart>>& starts,
                   const std::vector<RayHit>& hits, const ref::RadialSpace* radial = nullptr,
                   const ref::ChartMap& chart = ref::ChartMap::areal()) {
  ErrorStats s;
  std::vector<double> pos, dir, len, near_pos, sphere_pos;
  size_t hit_index = 0;
  s.near_mismatched = 0;
  for (size_t n = 0; n < rays.size(); ++n) {
    if (!starts[n] || exact[n].boundary == ref::ExitBoundary::kNoExit) {
      ++s.failed;
      continue;
    }
    const RayHit& h = hits[hit_index++];
    if (h.status == RayStatus::kMaxSteps) {
      ++s.max_steps;
      continue;
    }
    if (h.status != RayStatus::kBoundary) {
      ++s.failed;
      continue;
    }
    if (h.boundary_id != static_cast<int32_t>(exact[n].boundary)) {
      ++s.mismatched;
      if (rays[n].near) ++s.near_mismatched;
      continue;
    }
    const Vec3 p = chart_point(packed, h.base, h.position);
    const double e_pos = angle3(p, exact[n].point);
    pos.push_back(e_pos);
    if (radial && h.status == RayStatus::kBoundary) {
      const double radius =
          exact[n].boundary == ref::ExitBoundary::kOuter ? radial->r_out : radial->r_in;
      sphere_pos.push_back(
          angle3(exit_on_true_sphere(packed, h, chart.chart_radius(radius)), exact[n].point));
    }
    if (rays[n].near) near_pos.push_back(e_pos);
    len.push_back(std::abs(h.length - exact[n].length) / exact[n].length);
    dir.push_back(ref::angle_between(exit_direction(packed, h).embedding, exact[n].tangent));
  }
  s.rays = pos.size();
  s.position_median = quantile(pos, 0.5);
  s.position_p95 = quantile(pos, 0.95);
  s.length_median = quantile(len, 0.5);
  s.length_p95 = quantile(len, 0.95);
  s.near_position_median = quantile(near_pos, 0.5);
  s.near_position_p95 = quantile(near_pos, 0.95);
  if (!sphere_pos.empty()) s.sphere_position_median = quantile(sphere_pos, 0.5);
  s.near_rays = near_pos.size();
  if (!dir.empty()) {
    s.direction_median = quantile(dir, 0.5);
    s.direction_p95 = quantile(dir, 0.95);
  }
  return s;
}

// The picture row's fixed view of a space and the exact exit of every pixel's geodesic.
struct Picture {
  CameraSpec camera;
  std::vector<ref::ExitResult> exact;  // row-major
};

// The eye sits at areal radius 7 in the black hole (where the ragged rings were seen; the same
// point in either chart of it) and half-way through the shell elsewhere, looking at the centre.
Picture exact_picture(const std::string& space, const ref::RadialSpace& radial,
                      const ref::ChartMap& chart, int width, int height) {
  Picture p;
  const double eye_radius = radial.profile.kind() == ref::ProfileKind::kBlackhole
                                ? 7.0
                                : radial.r_in + 0.5 * (radial.r_out - radial.r_in);
  p.camera.eye = chart.chart_point({eye_radius, 0, 0});
  p.camera.look = {-1, 0, 0};
  p.camera.up = {0, 0, 1};
  p.camera.fov_degrees = 60;
  p.camera.width = width;
  p.camera.height = height;
  SpaceSpec spec;
  spec.space = space;
  p.exact = exact_view(spec, radial, p.camera);
  return p;
}

// Renders the picture's view (through the Camera, as `spacetrace render` does, walked by the
// double kernel of `model`) and scores every pixel against its exact exit: by the exit point on
// the mesh boundary, and by that point moved onto the true sphere (exit_on_true_sphere).
void picture_stats(const PackedMesh& packed, const PointLocator& locator,
                   const ref::RadialSpace& radial, const ref::ChartMap& chart,
                   const Picture& picture, LaunchModel launch, GeodesicModel model,
                   const FidelityOptions& options, ErrorStats& s) {
  CameraSpec spec = picture.camera;
  spec.launch = launch;
  spec.geodesics = model;
  const Camera camera(packed, locator, spec);
  auto walker = make_cpu_walker(packed, Precision::kDouble, options.threads, model);
  const std::vector<RayHit> exits = walker->walk(camera.all_rays(), options.max_steps);
  const ViewScore score = score_view(packed, radial, chart, picture.exact, exits);
  s.picture_pixels = score.pixels;
  s.picture_mismatched = score.wrong_boundary;
  s.picture_within_0_1_deg = score.within_0_1_deg;
  s.picture_within_0_5_deg = score.within_0_5_deg;
  s.picture_sphere_within_0_1_deg = score.sphere_within_0_1_deg;
  s.picture_sphere_within_0_5_deg = score.sphere_within_0_5_deg;
}

double order(double e_prev, double e, size_t n_prev, size_t n) {
  // Undefined when the mesh barely changed (the tolerance series of the black hole keeps the same
  // ~10k tets over several tolerances): a tiny log(h) ratio turns noise into huge "orders".
  if (!(e_prev > 0) || !(e > 0) || static_cast<double>(n) < 1.2 * static_cast<double>(n_prev))
    return 0;
  // h ~ n^(-1/3): log(h_prev / h) = log(n / n_prev) / 3.
  return std::log(e_prev / e) /
         (std::log(static_cast<double>(n) / static_cast<double>(n_prev)) / 3.0);
}

}  // namespace

FidelityTable run_fidelity_study(const FidelityOptions& options) {
  FidelityTable table;
  table.rays = options.rays;
  table.seed = options.seed;
  table.machine = machine_description();
  std::optional<OpenClDeviceInfo> device;
  if (options.opencl) {
    const std::vector<OpenClDeviceInfo> devices = list_opencl_devices();
    if (!devices.empty()) {
      device = devices.front();
      table.opencl_device = device->platform_name + " / " + device->device_name;
    }
  }
  auto say = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };

  for (const std::string& space : options.spaces) {
    const ref::RadialSpace radial = radial_reference(space);
    SpaceSpec space_spec;
    space_spec.space = space;
    const ref::ChartMap chart = reference_chart(space_spec);
    const std::vector<StudyRay> rays =
        study_rays(radial, chart, options.rays, options.near_fraction, options.seed);
    // The exact exits do not depend on the mesh: once per space.
    std::vector<ref::ExitResult> exact;
    exact.reserve(rays.size());
    for (const StudyRay& r : rays) exact.push_back(ref::exact_exit(radial, r.start, r.direction));
    const bool with_picture = options.picture_width > 0 && options.picture_height > 0;
    const Picture picture =
        with_picture
            ? exact_picture(space, radial, chart, options.picture_width, options.picture_height)
            : Picture{};

    for (const std::string series : {"uniform", "tolerance"}) {
      const auto& given = series == std::string("uniform") ? options.uniform : options.tolerance;
      auto it = given.find(space);
      const std::vector<double> values =
          it != given.end() ? it->second
                            : (series == std::string("uniform") ? default_uniform_series(space)
                                                                : default_tolerance_series(space));
      // An index, not a pointer: table.rows grows (and reallocates) inside the loop.
      long previous_index = -1;
      for (double value : values) {
        FidelityRow row;
        row.space = space;
        row.series = series;
        row.parameter = value;
        SpaceSpec spec;
        spec.space = space;
        if (row.series == "uniform")
          spec.resolution.max_edge = value;
        else
          spec.resolution.tolerance = value;
        GenerateOptions gen;
        gen.quiet = true;
        gen.run_checks = false;  // the meshing tests check these meshes; the study measures
        auto t0 = std::chrono::steady_clock::now();
        GenerateResult result = generate_space(spec, gen);
        row.mesh_seconds = seconds_since(t0);
        row.achieved_deviation = result.max_deviation;
        row.tets = result.mesh.tet_count();
        row.vertices = result.mesh.vertex_count();
        const PackedMesh packed = pack_bases(result.mesh);
        const PointLocator locator(packed);
        std::vector<std::optional<RayStart>> starts;
        std::vector<RayStart> walk_rays;
        for (const StudyRay& r : rays) {
          starts.push_back(chart_ray(packed, locator, r.chart_start, r.chart_direction));
          if (starts.back()) walk_rays.push_back(*starts.back());
        }

        auto run = [&](Walker& walker) {
          auto t = std::chrono::steady_clock::now();
          const std::vector<RayHit> hits = walker.walk(walk_rays, options.max_steps);
          const double secs = seconds_since(t);
          ErrorStats s = compare(packed, rays, exact, starts, hits, nullptr, chart);
          s.trace_seconds = secs;
          return s;
        };
        {
          auto cpu = make_cpu_walker(packed, Precision::kDouble, options.threads);
          auto t = std::chrono::steady_clock::now();
          const std::vector<RayHit> hits = cpu->walk(walk_rays, options.max_steps);
          const double secs = seconds_since(t);
          row.engines["cpu-double"] = compare(packed, rays, exact, starts, hits, &radial, chart);
          row.engines["cpu-double"].trace_seconds = secs;
          // The same hits against exact geodesics started along the mesh's own first direction
          // (an R^4 vector, so the areal chart's least squares at the areal start finds it).
          std::vector<ref::ExitResult> matched(rays.size());
          for (size_t n = 0; n < rays.size(); ++n)
            matched[n] = starts[n]
                             ? ref::exact_exit(radial, rays[n].start,
                                               matched_chart_direction(radial.profile, packed,
                                                                       rays[n].start, *starts[n]))
                             : exact[n];
          row.engines["cpu-double-matched-start"] = compare(packed, rays, matched, starts, hits);
          if (with_picture)
            picture_stats(packed, locator, radial, chart, picture, LaunchModel::kAffine,
                          GeodesicModel::kFlat, options, row.engines["cpu-double"]);
        }
        if (options.models) {
          std::vector<std::optional<RayStart>> smooth_starts;
          std::vector<RayStart> smooth_walk_rays;
          for (const StudyRay& r : rays) {
            // Walked by the smooth models only (an engine with the smooth launch).
            smooth_starts.push_back(chart_ray(packed, locator, r.chart_start, r.chart_direction,
                                              "direction", LaunchModel::kSmooth,
                                              GeodesicModel::kSmooth));
            if (smooth_starts.back()) smooth_walk_rays.push_back(*smooth_starts.back());
          }
          std::optional<PackedMesh> estimated;
          for (const FidelityEngine& engine : fidelity_model_engines()) {
            if (engine.name == "cpu-double") continue;  // measured above
            if (!options.variants && engine.name != "smooth" && engine.name != "flat-smooth-launch")
              continue;
            const GeodesicModel model = parse_geodesic_model(engine.geodesics, "geodesics");
            const LaunchModel launch = parse_launch_model(engine.launch, "launch");
            const PackedMesh* mesh = &packed;
            if (engine.estimated_normals) {
              if (!estimated) {
                estimated = packed;
                estimated->vertex_normals = estimate_vertex_normals(result.mesh);
              }
              mesh = &*estimated;
            }
            std::optional<PackedMesh> with_metric;
            if (model == GeodesicModel::kConnection) {
              // Where the space gives no regular chart metric on the mesh (the black hole's
              // areal chart is infinite on the horizon) the connection model cannot run: no row.
              try {
                with_metric = *mesh;
                // The camera's frame is then orthonormal in the metric at the eye.
                with_metric->metric = connection_metric(*mesh);
                (void)connection_tets(*with_metric, with_metric->metric);
              } catch (const Error& e) {
                say(space + ": no connection row (" + e.what() + ")");
                continue;
              }
              mesh = &*with_metric;
            }
            const bool smooth_launch = launch == LaunchModel::kSmooth;
            const auto& engine_starts = smooth_launch ? smooth_starts : starts;
            auto walker = make_cpu_walker(*mesh, Precision::kDouble, options.threads, model);
            auto t = std::chrono::steady_clock::now();
            const std::vector<RayHit> hits =
                walker->walk(smooth_launch ? smooth_walk_rays : walk_rays, options.max_steps);
            const double secs = seconds_since(t);
            ErrorStats e = compare(*mesh, rays, exact, engine_starts, hits, &radial, chart);
            e.trace_seconds = secs;
            if (with_picture)
              picture_stats(*mesh, locator, radial, chart, picture, launch, model, options, e);
            row.engines[engine.name] = e;
          }
        }
        if (options.cpu_float)
          row.engines["cpu-float"] =
              run(*make_cpu_walker(packed, Precision::kFloat, options.threads));
        if (device)
          row.engines["opencl-float"] =
              run(*make_opencl_walker(packed, device->platform, device->device, Precision::kFloat));
        if (previous_index >= 0) {
          const FidelityRow* previous = &table.rows[static_cast<size_t>(previous_index)];
          const ErrorStats& a = previous->engines.at("cpu-double");
          const ErrorStats& b = row.engines.at("cpu-double");
          row.order_position =
              order(a.position_median, b.position_median, previous->tets, row.tets);
          row.order_direction =
              order(a.direction_median, b.direction_median, previous->tets, row.tets);
          row.order_length = order(a.length_median, b.length_median, previous->tets, row.tets);
          for (auto& [name, e] : row.engines) {
            auto before = previous->engines.find(name);
            if (before != previous->engines.end())
              e.order_position = order(before->second.position_median, e.position_median,
                                       previous->tets, row.tets);
          }
          row.order_position_matched = order(
              previous->engines.at("cpu-double-matched-start").position_median,
              row.engines.at("cpu-double-matched-start").position_median, previous->tets, row.tets);
        }
        std::ostringstream line;
        line << space << " " << series << " " << value << ": " << row.tets << " tets, median "
             << "position error " << row.engines.at("cpu-double").position_median << " rad";
        if (row.engines.count("smooth"))
          line << " (smooth: " << row.engines.at("smooth").position_median << " rad)";
        say(line.str());
        table.rows.push_back(row);
        previous_index = static_cast<long>(table.rows.size()) - 1;
      }
    }
  }
  return table;
}

namespace {
std::string sci(double v, int digits = 3) {
  if (v < 0) return "-";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
std::string fixed(double v, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}
}  // namespace

std::string fidelity_markdown(const FidelityTable& table) {
  std::ostringstream md;
  md << "Rays: " << table.rays << " per space (seed " << table.seed
     << "), the same set at every resolution. Machine: " << table.machine
     << ". OpenCL: " << (table.opencl_device.empty() ? "none" : table.opencl_device) << ".\n\n";
  md << "Errors of the CPU reference in double (the kernel's own arithmetic). pos = angle between "
        "the mesh exit point and the exact one, seen from the centre, on the boundary sphere; dir "
        "= angle between the exit directions in R^4; len = relative length error. p = observed "
        "order against h ~ tets^(-1/3), from the previous row.\n\n";
  md << "| space | series | parameter | tets | pos median | pos p95 | dir median | dir p95 | len "
        "median | len p95 | near pos median | pos median, start matched | p(pos) | p(dir) | p(len) "
        "| "
        "p(pos, start matched) | mismatched | failed | max_steps |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FidelityRow& r : table.rows) {
    const ErrorStats& e = r.engines.at("cpu-double");
    const ErrorStats& m = r.engines.at("cpu-double-matched-start");
    md << "| " << r.space << " | " << r.series << " | " << r.parameter << " | " << r.tets << " | "
       << sci(e.position_median) << " | " << sci(e.position_p95) << " | " << sci(e.direction_median)
       << " | " << sci(e.direction_p95) << " | " << sci(e.length_median) << " | "
       << sci(e.length_p95) << " | " << sci(e.near_position_median) << " | "
       << sci(m.position_median) << " | " << (r.order_position != 0 ? fixed(r.order_position) : "")
       << " | " << (r.order_direction != 0 ? fixed(r.order_direction) : "") << " | "
       << (r.order_length != 0 ? fixed(r.order_length) : "") << " | "
       << (r.order_position_matched != 0 ? fixed(r.order_position_matched) : "") << " | "
       << e.mismatched << " | " << e.failed << " | " << e.max_steps << " |\n";
  }
  bool any_models = false;
  for (const FidelityRow& r : table.rows) any_models = any_models || r.engines.count("smooth");
  if (any_models) {
    md << "\nGeodesic models side by side on the same rays and meshes (CPU double). Engines: ";
    for (const FidelityEngine& e : fidelity_model_engines())
      md << "`" << e.name << "` = " << e.geodesics << " geodesics, " << e.launch << " launch"
         << (e.estimated_normals ? ", normals estimated from the mesh" : "") << "; ";
    md << "near = the near-horizon rays (aimed to graze the inner sphere); picture = a "
          "pinhole view from a fixed eye (see docs/tracer.md), the share of pixels within 0.1 "
          "and 0.5 degrees of the exact exit (wrong boundary = outside). p = observed order of "
          "the pos median.\n\n";
    md << "| space | series | parameter | tets | engine | pos median | pos median, on sphere | "
          "pos p95 | dir median | near pos median | near pos p95 | p(pos) | mismatched | near "
          "mismatched | failed | picture <= 0.1 deg | picture <= 0.5 deg | on sphere <= 0.1 deg | "
          "on sphere <= 0.5 deg | picture wrong boundary |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const FidelityRow& r : table.rows)
      for (const FidelityEngine& engine : fidelity_model_engines()) {
        auto it = r.engines.find(engine.name);
        if (it == r.engines.end()) continue;
        const ErrorStats& e = it->second;
        const bool pic = e.picture_within_0_1_deg >= 0;
        md << "| " << r.space << " | " << r.series << " | " << r.parameter << " | " << r.tets
           << " | " << engine.name << " | " << sci(e.position_median) << " | "
           << sci(e.sphere_position_median) << " | " << sci(e.position_p95) << " | "
           << sci(e.direction_median) << " | " << sci(e.near_position_median) << " | "
           << sci(e.near_position_p95) << " | "
           << (e.order_position != 0 ? fixed(e.order_position) : "") << " | " << e.mismatched
           << " | " << e.near_mismatched << " | " << e.failed << " | "
           << (pic ? fixed(100 * e.picture_within_0_1_deg, 1) + "%" : "-") << " | "
           << (pic ? fixed(100 * e.picture_within_0_5_deg, 1) + "%" : "-") << " | "
           << (pic ? fixed(100 * e.picture_sphere_within_0_1_deg, 1) + "%" : "-") << " | "
           << (pic ? fixed(100 * e.picture_sphere_within_0_5_deg, 1) + "%" : "-") << " | "
           << (pic ? std::to_string(e.picture_mismatched) : "-") << " |\n";
      }
  }
  md << "\nThe same rays in float, on the CPU reference and on OpenCL (position and length "
        "medians):\n\n";
  md << "| space | series | parameter | tets | cpu-double pos | cpu-float pos | opencl-float pos | "
        "cpu-double len | cpu-float len | opencl-float len |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FidelityRow& r : table.rows) {
    auto cell = [&](const char* engine, bool position) {
      auto it = r.engines.find(engine);
      if (it == r.engines.end()) return std::string("-");
      return sci(position ? it->second.position_median : it->second.length_median);
    };
    md << "| " << r.space << " | " << r.series << " | " << r.parameter << " | " << r.tets << " | "
       << cell("cpu-double", true) << " | " << cell("cpu-float", true) << " | "
       << cell("opencl-float", true) << " | " << cell("cpu-double", false) << " | "
       << cell("cpu-float", false) << " | " << cell("opencl-float", false) << " |\n";
  }
  return md.str();
}

std::string fidelity_json(const FidelityTable& table) {
  nlohmann::json j;
  j["rays"] = table.rays;
  j["seed"] = table.seed;
  j["machine"] = table.machine;
  j["opencl_device"] = table.opencl_device;
  j["rows"] = nlohmann::json::array();
  for (const FidelityRow& r : table.rows) {
    nlohmann::json row{{"space", r.space},
                       {"series", r.series},
                       {"parameter", r.parameter},
                       {"tets", r.tets},
                       {"vertices", r.vertices},
                       {"mesh_seconds", r.mesh_seconds},
                       {"achieved_deviation", r.achieved_deviation},
                       {"order_position", r.order_position},
                       {"order_direction", r.order_direction},
                       {"order_length", r.order_length},
                       {"order_position_start_matched", r.order_position_matched}};
    for (const auto& [name, e] : r.engines) {
      nlohmann::json s{{"rays", e.rays},
                       {"mismatched", e.mismatched},
                       {"failed", e.failed},
                       {"max_steps", e.max_steps},
                       {"position_median_rad", e.position_median},
                       {"position_p95_rad", e.position_p95},
                       {"length_rel_median", e.length_median},
                       {"length_rel_p95", e.length_p95},
                       {"near_position_median_rad", e.near_position_median},
                       {"near_position_p95_rad", e.near_position_p95},
                       {"near_rays", e.near_rays},
                       {"position_on_sphere_median_rad", e.sphere_position_median},
                       {"near_mismatched", e.near_mismatched},
                       {"order_position", e.order_position},
                       {"trace_seconds", e.trace_seconds}};
      if (e.picture_within_0_1_deg >= 0) {
        s["picture_pixels"] = e.picture_pixels;
        s["picture_mismatched"] = e.picture_mismatched;
        s["picture_within_0_1_deg"] = e.picture_within_0_1_deg;
        s["picture_within_0_5_deg"] = e.picture_within_0_5_deg;
        s["picture_on_sphere_within_0_1_deg"] = e.picture_sphere_within_0_1_deg;
        s["picture_on_sphere_within_0_5_deg"] = e.picture_sphere_within_0_5_deg;
      }
      if (e.direction_median >= 0) {
        s["direction_median_rad"] = e.direction_median;
        s["direction_p95_rad"] = e.direction_p95;
      }
      row["engines"][name] = s;
    }
    j["rows"].push_back(row);
  }
  return j.dump(2) + "\n";
}

}  // namespace spacemesh::bench
