// Helpers shared by the fidelity study and the speed benchmark.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/reference/chart_map.h"
#include "spacemesh/reference/radial_geodesic.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::bench {

// "CPU model, N hardware threads", from /proc/cpuinfo where it exists.
std::string machine_description();

// The exact reference of a space the registry gives one (FidelityDefaults::radial_reference), at
// the space's default parameters and domain.
reference::RadialSpace radial_reference(const std::string& space);
// The same at a spec's parameters (defaults for the ones it leaves out) and domain.
reference::RadialSpace radial_reference(const SpaceSpec& spec);

// How the mesh chart of a space with a radial reference relates to the reference's areal chart
// (FidelityDefaults::reference_chart), at the spec's parameters: the identity for most.
reference::ChartMap reference_chart(const SpaceSpec& spec);

// The angle between two chart points seen from the origin (radians).
double angle3(const Vec3& a, const Vec3& b);

// A mesh ray's exit point moved along its exit direction onto the true sphere |p| = radius.
Vec3 exit_on_true_sphere(const PackedMesh& packed, const RayHit& exit, double radius);

// The exact exit of every pixel's geodesic (row-major) of the pinhole view `camera` (its eye,
// look, up, fov and size, in the mesh chart) in the space of `spec` (whose exact reference is
// `radial`). Each pixel's chart direction is the Camera's formula with the frame orthonormal in
// the exact metric J^T J at the eye, which is what the smooth launch aims at; it is taken to the
// reference's chart by reference_chart(spec). The exits are in the reference's chart.
std::vector<reference::ExitResult> exact_view(const SpaceSpec& spec,
                                              const reference::RadialSpace& radial,
                                              const CameraSpec& camera);

// A traced view against its exact exits: of the pixels whose exact geodesic leaves the space,
// the share whose exit point (seen from the centre) is within 0.1 and 0.5 degrees of the exact
// one, on the mesh boundary and moved onto the true sphere; a pixel that leaves through the wrong
// boundary (or not at all) counts as outside.
struct ViewScore {
  size_t pixels = 0;          // pixels with an exact exit
  size_t wrong_boundary = 0;  // walked to a boundary other than the exact one
  size_t not_boundary = 0;    // walked to max_steps or lost as degenerate
  double within_0_1_deg = 0, within_0_5_deg = 0;
  double sphere_within_0_1_deg = 0, sphere_within_0_5_deg = 0;
  double median_degrees = 0;  // over the pixels on the right boundary, on the mesh boundary
};
// `chart` is the mesh chart against the reference's (reference_chart): it places the true
// spheres in the mesh chart.
ViewScore score_view(const PackedMesh& packed, const reference::RadialSpace& radial,
                     const reference::ChartMap& chart,
                     const std::vector<reference::ExitResult>& exact,
                     const std::vector<RayHit>& hits);

}  // namespace spacemesh::bench
