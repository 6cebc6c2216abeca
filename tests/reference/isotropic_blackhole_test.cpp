// The connection model walks blackhole-isotropic (the black hole outside its horizon in the
// isotropic chart, where the metric is finite on the horizon) and lands where the exact geodesics
// of the areal reference leave, the starts and exits taken between the charts by
// reference::ChartMap. Rays from the middle of the shell and rays that turn just above the
// horizon or hit it at a grazing angle, as in the fidelity study.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/chart_map.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/connection.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh {
namespace {

namespace ref = reference;

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 1e-3) return {v[0] / l, v[1] / l, v[2] / l};
  }
}

struct Ray {
  Vec3 start, direction;  // in the areal chart
  bool near = false;
};

// 32 rays from the middle of the shell in uniform directions and 16 aimed inward with angular
// momentum L = rs (1 +- 0.1): half turn just above the horizon, half fall through it grazing.
std::vector<Ray> rays(const ref::RadialSpace& s) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const double span = s.r_out - s.r_in;
  std::vector<Ray> out;
  for (int n = 0; n < 32; ++n) {
    const Vec3 e = random_unit(rng);
    const double r0 = s.r_in + span * (0.2 + 0.6 * u(rng));
    out.push_back({{r0 * e[0], r0 * e[1], r0 * e[2]}, random_unit(rng), false});
  }
  for (int n = 0; n < 16; ++n) {
    const Vec3 e = random_unit(rng);
    Vec3 t = random_unit(rng);
    const double along = t[0] * e[0] + t[1] * e[1] + t[2] * e[2];
    for (int i = 0; i < 3; ++i) t[i] -= along * e[i];
    const double tn = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    const double r0 = s.r_in + span * (0.35 + 0.5 * u(rng));
    const double L = s.r_in * (0.9 + 0.2 * u(rng));
    const double sin_a = L / r0, cos_a = -std::sqrt(1 - sin_a * sin_a);
    const double vr = cos_a * std::sqrt(s.profile.inverse_metric_a(r0));
    Ray ray;
    for (int i = 0; i < 3; ++i) {
      ray.start[i] = r0 * e[i];
      ray.direction[i] = vr * e[i] + sin_a * t[i] / tn;
    }
    ray.near = true;
    out.push_back(ray);
  }
  return out;
}

TEST(IsotropicBlackhole, ConnectionWalkLandsOnTheExactExits) {
  SpaceSpec spec;
  spec.space = "blackhole-isotropic";
  spec.resolution.tolerance = 0.02;  // 48990 tets at the defaults
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  PackedMesh mesh = pack_bases(generate_space(spec, options).mesh);
  mesh.metric = connection_metric(mesh);
  const PointLocator locator(mesh);
  const ref::RadialSpace areal = ref::radial_space("blackhole", {});
  const ref::ChartMap chart = ref::ChartMap::isotropic(1.0);

  const std::vector<Ray> set = rays(areal);
  std::vector<ref::ExitResult> exact;
  for (const Ray& r : set) exact.push_back(ref::exact_exit(areal, r.start, r.direction));
  size_t inner = 0;
  for (const ref::ExitResult& e : exact) inner += e.boundary == ref::ExitBoundary::kInner;
  // Both boundaries are reached: the rays cover the ones that fall through the horizon.
  EXPECT_GE(inner, 4u);
  EXPECT_LE(inner, set.size() - 20);

  // Every ray's exit error (the angle seen from the centre, the same in both charts) under a
  // model, split into mid-shell and near-horizon rays, each sorted.
  struct Errors {
    std::vector<double> mid, near;
  };
  auto walk = [&](GeodesicModel model, LaunchModel launch) {
    std::vector<RayStart> starts;
    for (const Ray& r : set) {
      const std::optional<RayStart> start =
          chart_ray(mesh, locator, chart.chart_point(r.start),
                    chart.chart_direction(r.start, r.direction), "direction", launch, model);
      EXPECT_TRUE(start.has_value());
      if (!start) return Errors{};
      starts.push_back(*start);
    }
    const std::vector<RayHit> hits =
        make_cpu_walker(mesh, Precision::kDouble, 0, model)->walk(starts, 100000);
    Errors errors;
    for (size_t n = 0; n < set.size(); ++n) {
      // A ray through the wrong boundary (or none) counts as half a turn off.
      const bool right = hits[n].status == RayStatus::kBoundary &&
                         hits[n].boundary_id == static_cast<int32_t>(exact[n].boundary);
      const double error =
          right ? ref::angle_between(chart_point(mesh, hits[n].base, hits[n].position),
                                     exact[n].point)
                : M_PI;
      (set[n].near ? errors.near : errors.mid).push_back(error);
    }
    std::sort(errors.mid.begin(), errors.mid.end());
    std::sort(errors.near.begin(), errors.near.end());
    return errors;
  };
  auto median = [](const std::vector<double>& v) { return v[v.size() / 2]; };

  const Errors connection = walk(GeodesicModel::kConnection, LaunchModel::kAffine);
  ASSERT_EQ(connection.mid.size(), 32u);
  ASSERT_EQ(connection.near.size(), 16u);
  // Measured: mid-shell rays 8e-5 to 3.3e-3 rad, median 1.1e-3 (the mesh boundary's polyhedral
  // error alone is ~1e-3); near-horizon rays median 9.8e-3, worst 0.105 (a grazing ray, whose
  // exit swings by radians per unit of L). Bounds at twice those.
  EXPECT_LT(connection.mid.back(), 7e-3);
  EXPECT_LT(median(connection.mid), 2.5e-3);
  EXPECT_GT(median(connection.mid), 1e-5);  // a real comparison, not one that never ran
  EXPECT_LT(median(connection.near), 0.02);
  EXPECT_LT(connection.near.back(), 0.25) << "every near-horizon ray by the right boundary";

  // Smooth-quadratic on the same mesh and rays (its exact normals; the study's 1000 rays: near
  // median 0.138 rad against the connection's 7.3e-3): the connection is the better model here.
  const Errors quadratic = walk(GeodesicModel::kSmoothQuadratic, LaunchModel::kSmooth);
  ASSERT_EQ(quadratic.near.size(), 16u);
  EXPECT_LT(median(connection.near), median(quadratic.near) / 3);
}

}  // namespace
}  // namespace spacemesh
