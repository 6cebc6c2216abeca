// Navigation (tracer/include/spacemesh/tracer/navigation.h): flights along geodesics with the
// frame carried tet to tet, turns, the chart conversions, and stopping at the boundary; in flat
// space against straight lines, on curved meshes against the walk kernel's own rays and their
// reversals, and in the black hole against the closed-form proper radial distance.
#include "spacemesh/tracer/navigation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "space_fixtures.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"
#include "test_meshes.h"
#include "tracer_test_util.h"

namespace spacemesh::test {
namespace {

// A flat box whose vertices carry the flat normal and identity Jacobians, so that both geodesic
// models and both launches run on it (and must all be straight lines).
PackedMesh flat_box(int cells = 6) {
  SpaceMesh space = grid_mesh({0, 0, 0}, {4, 3, 2}, {cells, cells, cells});
  for (size_t v = 0; v < space.vertex_count(); ++v) {
    space.vertex_normals.push_back({0, 0, 0, 1});
    space.vertex_jacobians.push_back({Vec4{1, 0, 0, 0}, Vec4{0, 1, 0, 0}, Vec4{0, 0, 1, 0}});
  }
  return pack_bases(space);
}

const PackedMesh& bumpy() {
  static const PackedMesh mesh =
      pack_bases(grid_mesh({-2, -2, -2}, {2, 2, 2}, {9, 9, 9}, bumpy_embedding));
  return mesh;
}

// s(r) = sqrt(r (r - rs)) + rs ln(sqrt(r) + sqrt(r - rs)): the proper radial distance on
// Flamm's paraboloid up to a constant, since ds/dr = 1 / sqrt(1 - rs / r).
double flamm_distance(double r, double rs) {
  return std::sqrt(r * (r - rs)) + rs * std::log(std::sqrt(r) + std::sqrt(r - rs));
}

Vec4 r4(const PackedMesh& mesh, const NavigationState& s, const Bary& d) {
  return r4_direction(mesh, s.base, d);
}

constexpr GeodesicModel kModels[] = {GeodesicModel::kFlat, GeodesicModel::kSmooth};

TEST(Navigation, FlatForwardStrafeAndVerticalMoveExactlyAlongTheFrame) {
  const PackedMesh mesh = flat_box();
  const PointLocator locator(mesh);
  const Vec3 eye{0.7, 1.3, 0.9};
  const Vec3 look = normalized(Vec3{1, 0.4, 0.3});
  const Vec3 up_guess{0, 0, 1};
  const Vec3 right = normalized(cross(look, up_guess));
  const Vec3 up = cross(right, look);
  for (GeodesicModel model : kModels)
    for (LaunchModel launch : {LaunchModel::kAffine, LaunchModel::kSmooth}) {
      const NavigationMesh nav(mesh, model);
      const NavigationState start = navigation_state(mesh, locator, {eye, look, up_guess}, launch);
      struct Case {
        MoveDirection direction;
        double distance;
        Vec3 along;
      };
      for (const Case& c :
           {Case{MoveDirection::kForward, 2.1, look}, Case{MoveDirection::kForward, -0.5, look},
            Case{MoveDirection::kStrafe, 0.8, right}, Case{MoveDirection::kVertical, -0.6, up}}) {
        MoveOptions options;
        options.distance = c.distance;
        options.direction = c.direction;
        const MoveResult moved = move(nav, start, options);
        ASSERT_EQ(moved.status, MoveStatus::kOk);
        EXPECT_NEAR(moved.distance, std::abs(c.distance), 1e-12);
        const ChartView view = chart_view(mesh, moved.state, launch);
        const Vec3 expected = add(eye, scale(c.along, c.distance));
        EXPECT_LT(distance(view.eye, expected), 1e-12) << geodesic_model_name(model);
        // The frame is carried unchanged through flat space.
        EXPECT_LT(distance(view.look, look), 1e-12);
        EXPECT_LT(distance(view.up, up), 1e-12);
        if (c.direction == MoveDirection::kForward && c.distance > 1) {
          EXPECT_GT(moved.crossings, 5);
        }
      }
    }
}

// How far a flight of `distance` and back (or the same flight in `pieces` moves) ends from
// the start (or from the flight in one move): the largest chart difference of eye, look and up.
double chart_gap(const PackedMesh& mesh, const NavigationState& a, const NavigationState& b) {
  const ChartView x = chart_view(mesh, a), y = chart_view(mesh, b);
  return std::max({distance(x.eye, y.eye), distance(x.look, y.look), distance(x.up, y.up)});
}

NavigationState bumpy_start(const PackedMesh& mesh) {
  return navigation_state(mesh, PointLocator(mesh),
                          {{0.31, 0.52, 0.43}, {1, 0.37, -0.21}, {0.1, 0.2, 1}});
}

double return_gap(const PackedMesh& mesh, GeodesicModel model, double distance) {
  const NavigationMesh nav(mesh, model);
  const NavigationState start = bumpy_start(mesh);
  MoveOptions options;
  options.distance = distance;
  const MoveResult there = move(nav, start, options);
  EXPECT_EQ(there.status, MoveStatus::kOk);
  EXPECT_GT(there.crossings, 5);
  EXPECT_GT(chart_gap(mesh, start, there.state), 1.0);  // the flight went somewhere
  options.distance = -distance;
  const MoveResult back = move(nav, there.state, options);
  EXPECT_EQ(back.status, MoveStatus::kOk);
  EXPECT_NEAR(back.distance, distance, 1e-12);
  return chart_gap(mesh, start, back.state);
}

double split_gap(const PackedMesh& mesh, GeodesicModel model, double distance, int pieces) {
  const NavigationMesh nav(mesh, model);
  const NavigationState start = bumpy_start(mesh);
  MoveOptions options;
  options.distance = distance;
  const MoveResult whole = move(nav, start, options);
  NavigationState s = start;
  options.distance = distance / pieces;
  double covered = 0;
  for (int n = 0; n < pieces; ++n) {
    const MoveResult r = move(nav, s, options);
    EXPECT_EQ(r.status, MoveStatus::kOk);
    covered += r.distance;
    s = r.state;
  }
  EXPECT_NEAR(covered, whole.distance, 1e-12);
  return chart_gap(mesh, whole.state, s);
}

const PackedMesh& fine_bumpy() {
  static const PackedMesh mesh =
      pack_bases(grid_mesh({-2, -2, -2}, {2, 2, 2}, {18, 18, 18}, bumpy_embedding));
  return mesh;
}

// The flat walk is reversible: the unfolding maps back exactly. The smooth model turns the
// direction at each tet's exit while the tet's segment follows its entry direction, so a flight
// back takes the other chord of each tet: it returns to the model's accuracy, and closer on a
// finer mesh.
TEST(Navigation, ForwardThenBackwardReturnsToTheStart) {
  const PackedMesh flat = flat_box();
  for (GeodesicModel model : kModels) EXPECT_LT(return_gap(flat, model, 1.5), 1e-12);
  EXPECT_LT(return_gap(bumpy(), GeodesicModel::kFlat, 1.3), 1e-9);
  EXPECT_LT(return_gap(fine_bumpy(), GeodesicModel::kFlat, 1.3), 1e-9);
  const double coarse = return_gap(bumpy(), GeodesicModel::kSmooth, 1.3);
  const double fine = return_gap(fine_bumpy(), GeodesicModel::kSmooth, 1.3);
  std::printf("smooth return gap: %.3g (9 cells), %.3g (18 cells)\n", coarse, fine);
  EXPECT_LT(coarse, 5e-3);
  EXPECT_LT(fine, coarse / 2.5);
}

// A flight in pieces is the same flight: exactly in the flat walk; in the smooth model each stop
// inside a tet takes the turn so far (the frame there is the geodesic's), so the next piece's
// chord follows the turned direction: the same to the model's accuracy.
TEST(Navigation, FlightsSplitIntoPiecesEqualOneFlight) {
  EXPECT_LT(split_gap(bumpy(), GeodesicModel::kFlat, 1.7, 17), 1e-9);
  const double coarse = split_gap(bumpy(), GeodesicModel::kSmooth, 1.7, 17);
  const double fine = split_gap(fine_bumpy(), GeodesicModel::kSmooth, 1.7, 17);
  std::printf("smooth split gap: %.3g (9 cells), %.3g (18 cells)\n", coarse, fine);
  EXPECT_LT(coarse, 1e-3);
  EXPECT_LT(fine, coarse / 2.5);
}

// The flight is the walk kernel's ray: the same exit, length and crossings bit for bit, with look
// carried along as the ray's direction.
TEST(Navigation, AFlightToTheBoundaryIsTheKernelsRay) {
  for (const PackedMesh* mesh : {&bumpy(), &blackhole_mesh()})
    for (GeodesicModel model :
         {GeodesicModel::kFlat, GeodesicModel::kSmooth, GeodesicModel::kSmoothQuadratic}) {
      // smooth-quadratic needs a built-in space (the black hole; bumpy() is a test mesh).
      if (model == GeodesicModel::kSmoothQuadratic && mesh == &bumpy()) continue;
      SCOPED_TRACE(geodesic_model_name(model));
      const PointLocator locator(*mesh);
      const NavigationMesh nav(*mesh, model);
      const Vec3 eye = mesh == &bumpy() ? Vec3{0.3, -0.2, 0.1} : Vec3{-6, 2.5, 0.5};
      const NavigationState start =
          navigation_state(*mesh, locator, {eye, {1, 0.2, 0.1}, {0, 0, 1}});
      MoveOptions options;
      options.distance = 1000;
      const MoveResult flown = move(nav, start, options);
      ASSERT_EQ(flown.status, MoveStatus::kBoundary);
      RayStart ray;
      ray.base = start.base;
      ray.position = start.position;
      ray.direction = start.look;
      const RayHit hit = trace_path(*mesh, ray, 100000, model).hit;
      ASSERT_EQ(hit.status, RayStatus::kBoundary);
      EXPECT_EQ(flown.state.base, hit.base);
      EXPECT_EQ(flown.state.position, hit.position);
      EXPECT_EQ(flown.distance, hit.length);
      EXPECT_EQ(flown.crossings, hit.crossings);
      EXPECT_EQ(flown.boundary_id, hit.boundary_id);
      EXPECT_GT(flown.crossings, 5);
      const Vec4 look = r4(*mesh, flown.state, flown.state.look);
      const Vec4 walked = normalized(r4(*mesh, flown.state, hit.direction));
      EXPECT_LT(distance(look, walked), 1e-12) << geodesic_model_name(model);
      EXPECT_LT(frame_orthonormality_error(*mesh, flown.state), 1e-12);
    }
}

TEST(Navigation, ManyCrossingsKeepTheFrameOrthonormalInTheMetric) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  for (GeodesicModel model : kModels) {
    const NavigationMesh nav(mesh, model);
    NavigationState s = navigation_state(mesh, locator, {{-7, 1.5, 0.4}, {1, 0, 0.05}, {0, 0, 1}});
    int crossings = 0;
    // A wandering flight: forward, strafe and vertical moves with turns, through the lensing
    // region, reflected off nothing (a boundary stop turns it around).
    for (int n = 0; n < 300; ++n) {
      MoveOptions options;
      options.distance = 0.35;
      options.direction = n % 3 == 0   ? MoveDirection::kForward
                          : n % 3 == 1 ? MoveDirection::kStrafe
                                       : MoveDirection::kVertical;
      if (n % 3 == 0) s = turn(mesh, s, {7, -3, 11});
      const MoveResult r = move(nav, s, options);
      ASSERT_NE(r.status, MoveStatus::kDegenerate);
      crossings += r.crossings;
      s = r.state;
      if (r.status == MoveStatus::kBoundary) s = turn(mesh, s, {180, 0, 0});
      ASSERT_LT(frame_orthonormality_error(mesh, s), 1e-9) << n;
      const Bary right = navigation_right(mesh, s);
      ASSERT_NEAR(metric_dot(mesh, s.base, right, right), 1, 1e-9);
      ASSERT_NEAR(metric_dot(mesh, s.base, right, s.look), 0, 1e-9);
      ASSERT_NEAR(metric_dot(mesh, s.base, right, s.up), 0, 1e-9);
    }
    EXPECT_GT(crossings, 200) << geodesic_model_name(model);
  }
}

TEST(Navigation, AClosedLoopOfTurnsReturnsTheFrame) {
  const PackedMesh& mesh = bumpy();
  const PointLocator locator(mesh);
  const NavigationState start =
      navigation_state(mesh, locator, {{0.3, 0.1, -0.2}, {1, 0.3, 0.2}, {0, 0.1, 1}});
  for (int axis = 0; axis < 3; ++axis) {
    NavigationState s = start;
    for (int n = 0; n < 7; ++n)
      s = turn(mesh, s,
               {axis == 0 ? 360.0 / 7 : 0, axis == 1 ? 360.0 / 7 : 0, axis == 2 ? 360.0 / 7 : 0});
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(s.look[c], start.look[c], 1e-12);
      EXPECT_NEAR(s.up[c], start.up[c], 1e-12);
    }
  }
  // A quarter yaw looks right, a quarter pitch looks up, a quarter roll puts up to the right.
  const Bary right = navigation_right(mesh, start);
  const NavigationState yawed = turn(mesh, start, {90, 0, 0});
  const NavigationState pitched = turn(mesh, start, {0, 90, 0});
  const NavigationState rolled = turn(mesh, start, {0, 0, 90});
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(yawed.look[c], right[c], 1e-12);
    EXPECT_NEAR(yawed.up[c], start.up[c], 1e-12);
    EXPECT_NEAR(pitched.look[c], start.up[c], 1e-12);
    EXPECT_NEAR(pitched.up[c], -start.look[c], 1e-12);
    EXPECT_NEAR(rolled.up[c], right[c], 1e-12);
    EXPECT_NEAR(rolled.look[c], start.look[c], 1e-12);
  }
  // right is the chart's look x up, as the Camera's
  const PackedMesh flat = flat_box();
  const PointLocator flat_locator(flat);
  const NavigationState f = navigation_state(flat, flat_locator, {{1, 1, 1}, {1, 0, 0}, {0, 0, 1}});
  const TangentDirection r = tangent_direction(flat, f.base, navigation_right(flat, f));
  EXPECT_LT(distance(r.chart, Vec3{0, -1, 0}), 1e-12);
}

// Flamm's paraboloid: a radial flight from r0 covers s(r1) - s(r0) of proper distance to reach
// areal radius r1 (the chart radius), against r1 - r0 in the chart.
TEST(Navigation, RadialFlightInTheBlackHoleCoversTheProperDistance) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  const double rs = 1;
  const Vec3 radial = normalized(Vec3{0.3, 0.8, 0.52});
  const Vec3 up = normalized(cross(radial, Vec3{1, 0, 0}));
  struct Case {
    GeodesicModel model;
    LaunchModel launch;
    // In areal radius: the tets' edges are chords of the paraboloid, shorter than its arcs, so
    // on this mesh (max edge 1.3) both models overshoot by about 0.011 from r0 = 1.6.
    double tolerance;
  };
  // The closed form is the integral of ds/dr = 1 / sqrt(1 - rs/r).
  for (double r : {1.2, 2.0, 7.5}) {
    const double h = 1e-5;
    EXPECT_NEAR((flamm_distance(r + h, rs) - flamm_distance(r - h, rs)) / (2 * h),
                1 / std::sqrt(1 - rs / r), 1e-8);
  }
  for (const Case& c : {Case{GeodesicModel::kFlat, LaunchModel::kAffine, 0.02},
                        Case{GeodesicModel::kSmooth, LaunchModel::kSmooth, 0.02}})
    for (const auto& [r0, r1] : {std::pair{1.6, 8.0}, std::pair{3.0, 9.0}}) {
      const NavigationMesh nav(mesh, c.model);
      const NavigationState start =
          navigation_state(mesh, locator, {scale(radial, r0), radial, up}, c.launch);
      MoveOptions options;
      options.distance = flamm_distance(r1, rs) - flamm_distance(r0, rs);
      const MoveResult flown = move(nav, start, options);
      ASSERT_EQ(flown.status, MoveStatus::kOk);
      const ChartView view = chart_view(mesh, flown.state, c.launch);
      const double r = spacemesh::norm(view.eye);
      EXPECT_NEAR(r, r1, c.tolerance) << geodesic_model_name(c.model) << " from " << r0;
      // still radial, looking outward
      EXPECT_GT(spacemesh::dot(normalized(view.eye), radial), 0.995);
      EXPECT_GT(spacemesh::dot(normalized(view.look), normalized(view.eye)), 0.99);
      std::printf("radial %s r0 %.1f r1 %.1f: reached %.5f (chart distance would give %.3f)\n",
                  geodesic_model_name(c.model), r0, r1, r, r0 + options.distance);
    }
}

// Through the wormhole's throat: two Flamm sheets glued at r = rs, chart in isotropic radius
// rho (areal radius r = rho (1 + rs / (4 rho))^2 on both sheets, the throat at rho = rs / 4). A
// radial flight from areal radius r0 on sheet A of proper length (s(r0) - s(rs)) + (s(r1) - s(rs))
// comes out on sheet B (rho < rs / 4) at areal radius r1.
TEST(Navigation, RadialFlightThroughTheWormholeComesOutOnTheOtherSheet) {
  const PackedMesh& mesh = wormhole_mesh();
  const PointLocator locator(mesh);
  const double rs = 1;
  auto areal = [&](double rho) { return rho * std::pow(1 + rs / (4 * rho), 2); };
  const Vec3 radial = normalized(Vec3{0.3, -0.8, 0.52});
  const double rho0 = 3, r1 = 5;
  for (GeodesicModel model : kModels) {
    const NavigationMesh nav(mesh, model);
    const NavigationState start = navigation_state(
        mesh, locator, {scale(radial, rho0), scale(radial, -1), {1, 0, 0}}, LaunchModel::kSmooth);
    MoveOptions options;
    options.distance =
        flamm_distance(areal(rho0), rs) + flamm_distance(r1, rs) - 2 * flamm_distance(rs, rs);
    const MoveResult flown = move(nav, start, options);
    ASSERT_EQ(flown.status, MoveStatus::kOk);
    const double rho = spacemesh::norm(chart_view(mesh, flown.state).eye);
    EXPECT_LT(rho, rs / 4) << "still on sheet A";
    // On this coarse mesh (max edge 3) the flat walk comes out at 4.87, the smooth one at 5.01.
    EXPECT_NEAR(areal(rho), r1, model == GeodesicModel::kFlat ? 0.2 : 0.05)
        << geodesic_model_name(model);
    std::printf("wormhole %s: out at areal radius %.4f of %.1f\n", geodesic_model_name(model),
                areal(rho), r1);
  }
}

TEST(Navigation, FlightStopsAtTheBoundary) {
  const PackedMesh mesh = flat_box();
  const PointLocator locator(mesh);
  for (GeodesicModel model : kModels) {
    const NavigationMesh nav(mesh, model);
    const NavigationState start =
        navigation_state(mesh, locator, {{0.7, 1.3, 0.9}, {1, 0, 0}, {0, 0, 1}});
    MoveOptions options;
    options.distance = 100;
    const MoveResult out = move(nav, start, options);
    EXPECT_EQ(out.status, MoveStatus::kBoundary);
    EXPECT_NEAR(out.distance, 4 - 0.7, 1e-12);
    EXPECT_EQ(out.boundary_id, 0);
    EXPECT_LT(distance(chart_view(mesh, out.state).eye, Vec3{4, 1.3, 0.9}), 1e-12);
    // No tunnelling: further on goes nowhere; back in is free.
    const MoveResult again = move(nav, out.state, options);
    EXPECT_EQ(again.status, MoveStatus::kBoundary);
    EXPECT_EQ(again.distance, 0);
    options.distance = -1;
    const MoveResult back = move(nav, out.state, options);
    EXPECT_EQ(back.status, MoveStatus::kOk);
    EXPECT_LT(distance(chart_view(mesh, back.state).eye, Vec3{3, 1.3, 0.9}), 1e-12);
  }
  // The black hole's horizon is a boundary too.
  const PackedMesh& bh = blackhole_mesh();
  const PointLocator bh_locator(bh);
  const NavigationMesh nav(bh, GeodesicModel::kSmooth);
  MoveOptions inward;
  inward.distance = 50;
  const MoveResult fell =
      move(nav, navigation_state(bh, bh_locator, {{0, -5, 0.3}, {0, 1, 0}, {0, 0, 1}}), inward);
  EXPECT_EQ(fell.status, MoveStatus::kBoundary);
  EXPECT_EQ(bh.boundary_names[static_cast<size_t>(fell.boundary_id)], "inner");
}

// A step cap ends a flight that would go on (a looping space, here a short cap) with its own
// status and the distance covered so far.
TEST(Navigation, TheStepCapEndsAFlight) {
  const PackedMesh mesh = flat_box();
  const PointLocator locator(mesh);
  const NavigationMesh nav(mesh, GeodesicModel::kFlat);
  MoveOptions options;
  options.distance = 3;
  options.max_steps = 4;
  const MoveResult r = move(
      nav, navigation_state(mesh, locator, {{0.3, 0.2, 0.1}, {1, 0.7, 0.4}, {0, 0, 1}}), options);
  EXPECT_EQ(r.status, MoveStatus::kMaxSteps);
  EXPECT_GT(r.distance, 0);
  EXPECT_LT(r.distance, 3);
  EXPECT_EQ(std::string(move_status_name(r.status)), "max_steps");
}

TEST(Navigation, ChartViewsRoundTripAndRenderTheState) {
  const PackedMesh& mesh = blackhole_mesh();
  const PointLocator locator(mesh);
  for (LaunchModel launch : {LaunchModel::kAffine, LaunchModel::kSmooth}) {
    const NavigationMesh nav(mesh, GeodesicModel::kSmooth);
    MoveOptions options;
    options.distance = 3.3;
    const NavigationState s =
        move(nav, navigation_state(mesh, locator, {{-7, 1, 0.5}, {1, 0.1, 0}, {0, 0, 1}}, launch),
             options)
            .state;
    const ChartView view = chart_view(mesh, s, launch);
    const NavigationState again = navigation_state(mesh, locator, view, launch);
    ASSERT_EQ(again.tet(), s.tet());
    // The same point and frame, compared in R^4 (the bases may differ in slot).
    EXPECT_LT(distance(embedding_point(mesh, again.base, again.position),
                       embedding_point(mesh, s.base, s.position)),
              1e-12);
    EXPECT_LT(distance(r4(mesh, again, again.look), r4(mesh, s, s.look)), 1e-9);
    EXPECT_LT(distance(r4(mesh, again, again.up), r4(mesh, s, s.up)), 1e-9);
    // The camera of the chart view looks along the state's look (a 1x1 image's only pixel).
    CameraSpec spec;
    spec.width = spec.height = 1;
    const Camera camera(mesh, locator, camera_spec(view, launch, spec));
    const RayStart ray = camera.pixel_ray(0, 0);
    EXPECT_LT(distance(r4(mesh, s, s.look), r4_direction(mesh, ray.base, ray.direction)), 1e-9);
  }
}

TEST(Navigation, BadStatesAndViewsAreRefused) {
  const PackedMesh mesh = flat_box(2);
  const PointLocator locator(mesh);
  EXPECT_THROW(navigation_state(mesh, locator, {{9, 9, 9}, {1, 0, 0}, {0, 0, 1}}), Error);
  try {
    navigation_state(mesh, locator, {{1, 1, 1}, {1, 0, 0}, {2, 0, 0}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos);
  }
  EXPECT_THROW(navigation_state(mesh, locator, {{1, 1, 1}, {0, 0, 0}, {0, 0, 1}}), Error);
  const NavigationMesh nav(mesh, GeodesicModel::kFlat);
  NavigationState bad = navigation_state(mesh, locator, {{1, 1, 1}, {1, 0, 0}, {0, 0, 1}});
  MoveOptions options;
  options.distance = NAN;
  EXPECT_THROW(move(nav, bad, options), Error);
  bad.base = static_cast<int32_t>(mesh.bases.size());
  options.distance = 1;
  EXPECT_THROW(move(nav, bad, options), Error);
}

}  // namespace
}  // namespace spacemesh::test
