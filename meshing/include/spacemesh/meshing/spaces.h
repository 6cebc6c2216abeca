// Named spaces and the generate pipeline: spec -> chart domain -> TetGen -> lift to R^4 ->
// (error-driven refinement) -> checks.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/meshing/checks.h"
#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct Resolution {
  double max_volume = 0;     // chart volume bound per tet (TetGen -a); 0 = none
  double quality = 1.5;      // TetGen radius-edge bound (-q); 0 = no quality refinement
  double min_dihedral = 10;  // TetGen minimum dihedral angle in degrees (-q R/D), against slivers
  double max_edge = 0;       // bound on every tet's longest edge, measured in R^4; 0 = none
  // Embedded spaces: bound on embedding vs linear interpolation, in R^4. Metric spaces: bound on
  // the metric's relative variation over a tet (metric_relative_variation). 0 = none.
  double tolerance = 0;
  int sphere_subdivisions = -1;  // icosphere level for ball/shell boundaries; -1 = from sizes
  int max_refine_passes = 20;
};

// A space as a user specifies it, on the command line or in a TOML spec file.
struct SpaceSpec {
  std::string space = "flat";                // see list_spaces()
  std::map<std::string, double> parameters;  // space parameters, e.g. rs, r_in, r_out, k
  std::string domain;  // "box:...", "ball:R", "shell:R0,R1"; empty = the space's default
  // flat only: the box's axes whose opposite faces are glued ("x", "xy", "xyz", ...; empty =
  // none); see meshing/periodic.h and docs/gluing.md.
  std::string periodic;
  // flat with periodic z only: the z faces glued with a turn, "z:90" (the quarter-turn space with
  // periodic xyz), "z:180" (the half-turn space), "z:270"; empty = by translation.
  std::string twist;
  std::string w_expression;                  // expr/surfaces: w = f(x,y,z,r; params)
  std::vector<std::string> map_expressions;  // expr: four expressions for (X,Y,Z,W) instead
  // metric: the six components g11;g12;g13;g22;g23;g33 of the chart metric (meshing/metric.h)
  std::vector<std::string> metric_expressions;
  std::string outer_surface;                // surfaces: file of the outer boundary
  std::vector<std::string> inner_surfaces;  // surfaces: files of holes
  // The surfaces' content hashes (util/content_hash.h) as the spec stored with a mesh records
  // them; when given, generating refuses a surface file that changed since. Empty: not recorded
  // (a hand-written spec); otherwise one per inner surface.
  std::string outer_surface_hash;
  std::vector<std::string> inner_surface_hashes;
  Resolution resolution;
  // Extrusion recipes (meshing/extrude.h) read these; others ignore them.
  int steps = 0;
  std::string spacing;  // "linear" | "quadratic"
  int subdivisions = -1;
};

struct ParameterInfo {
  std::string name;
  double default_value;  // the default when every other parameter has its default
  std::string meaning;
  // When set, the default scales with this other parameter: default_value times its value over
  // its own default (blackhole's r_out defaults to 10 rs).
  std::string relative_to = {};
};

// What the fidelity study (bench/) needs of a space with an exact reference.
struct FidelityDefaults {
  // The reference::radial_space profile that gives exact geodesics; empty when there is none.
  std::string radial_reference;
  std::vector<double> uniform_max_edges;        // the documented max_edge series, coarse to fine
  std::vector<double> tolerances;               // the documented tolerance series
  std::vector<double> quick_uniform_max_edges;  // a coarse max_edge series for the ctest
  // The mesh's chart against the reference's areal one: empty for the same chart, "isotropic"
  // for the isotropic chart of the Schwarzschild slice (reference/chart_map.h), whose rs is the
  // space's parameter rs.
  std::string reference_chart = {};
};

// A camera placement that shows the space's interesting part (used by the bench's frames).
struct ViewPoint {
  Vec3 eye;
  Vec3 look;
  Vec3 up;
  double fov_degrees;
};

struct SpaceInfo {
  std::string name;
  std::string summary;
  std::string chart;  // how chart coordinates relate to the embedding
  std::vector<ParameterInfo> parameters;
  std::string default_domain;  // empty when the space fixes its own domain
  std::vector<std::string> boundaries;
  bool extrusion_recipe = false;  // built by extrusion (meshing/extrude.h) rather than TetGen
  // Every piece of the space is flat and it bends only at creases (a polyhedral space such as
  // the cubic wormhole): the piecewise-flat walk is exact in it, and normals that are smoothed
  // across the creases would round off what is really a fold.
  bool flat_in_pieces = false;
  // The connection geodesic model (tracer/connection.h) is the default on the space's meshes
  // where it can walk them: measured better there than smooth-quadratic (docs/fidelity.md), so
  // default_geodesic_model takes it over the embedded models.
  bool connection_default = false;
  FidelityDefaults fidelity = {};
  std::optional<ViewPoint> view = {};
  // The spec settings the space takes, by their spec-file key (domain, w, map, outer, inner, the
  // resolution keys, steps, spacing, subdivisions); parameters are listed above. A spec that sets
  // any other is refused (spec_settings_given, require_applicable_settings).
  std::vector<std::string> settings = {};
  // What the space uses when none of max_volume, max_edge and tolerance is given (its builder
  // implements it; the shipped spec file gives the same or leaves it out), for --help and docs.
  std::string default_resolution = {};
};

const std::vector<SpaceInfo>& list_spaces();
const SpaceInfo& space_info(const std::string& name);  // throws Error for unknown names
std::string spaces_help_text();  // every space with its parameters, for --help
// The spaces with an exact radial reference, in registry order (the fidelity study's list).
std::vector<std::string> spaces_with_radial_reference();

// The space's parameters with the spec's values over the defaults (relative defaults follow the
// parameters they scale with). Unknown names, except for the expression spaces, and non-finite
// values throw an Error naming the parameter.
std::map<std::string, double> parameter_values(const std::string& space,
                                               const std::map<std::string, double>& given = {});

// The settings (spec-file keys, as in SpaceInfo::settings) that `spec` gives a value: strings and
// lists that are not empty, bounds that are set, quality and min_dihedral that differ from their
// defaults.
std::vector<std::string> spec_settings_given(const SpaceSpec& spec);
// Throws Error, naming the space, the setting and the settings the space takes, when the spec
// gives a setting that its space does not take (they would be silently ignored).
void require_applicable_settings(const SpaceSpec& spec);

// Sets one parameter from "NAME=VALUE" (VALUE a finite number). A missing NAME or '=' is a usage
// error, a VALUE that is not a finite number invalid input; both name `option` and the text.
void set_parameter(SpaceSpec& spec, const std::string& name_equals_value,
                   const std::string& option);

// Where a long TetGen refinement stands: reported about once a second while it runs (only for
// max_edge/tolerance refinement, whose hook sees TetGen's progress), and once when it ends.
struct RefinementProgress {
  double tets = 0;      // tets so far (estimated from TetGen's memory growth while it runs)
  double max_tets = 0;  // the most tets the memory bound allows
  uint64_t memory_limit = 0;
  double seconds = 0;          // since this TetGen call began
  double tets_per_second = 0;  // over that time
  bool done = false;           // the last report of this TetGen call
};

struct GenerateOptions {
  bool quiet = false;
  std::function<void(const std::string&)> progress;  // called with one-line progress messages
  std::function<void(const RefinementProgress&)> refinement_progress;  // optional
  bool run_checks = true;
  CheckOptions check_options;
  // Generation is refused, before TetGen or an extrusion runs, when the mesh's memory estimate
  // exceeds this many bytes; 0 means default_memory_limit() (meshing/limits.h).
  uint64_t max_memory_bytes = 0;
  // Renumber the tets along a Morton curve (reorder_tets_for_locality) for the tracer's caches.
  bool reorder_for_locality = true;
};

struct GenerateResult {
  SpaceMesh mesh;
  CheckReport checks;
  double tetgen_seconds = 0;    // time inside TetGen
  double overhead_seconds = 0;  // everything else: domain, lift, refinement bookkeeping
  double max_deviation = 0;     // achieved max normal distance of the tets from the space
  int refine_passes = 0;
};

// Loads surfaces for kSurfaces specs: set by io (OpenMesh) so meshing stays free of it.
using SurfaceLoader = std::function<TriangleSurface(const std::string& path)>;

GenerateResult generate_space(const SpaceSpec& spec, const GenerateOptions& options = {},
                              const SurfaceLoader& load_surface = {});

// The embedding of a named space with its parameters (throws for unknown spaces).
struct Embedding;
Embedding space_embedding(const SpaceSpec& spec);
// The chart metric of a metric space (hyperbolic, spherical, ellis, kerr-slice, metric), with its
// parameters resolved as generate_space resolves them; empty for a space given by an embedding.
Metric space_metric(const SpaceSpec& spec);

// Per tet, the largest distance of its linear interpolation from the embedded space, measured
// along the space's normal (to first order) at lattice samples inside the tet: what the
// tolerance bounds.
std::vector<double> tet_deviations(const SpaceMesh& mesh, const Embedding& embedding);

// TOML spec files (toml++). Unknown keys, wrong types, missing values, unknown spaces and
// parameter names the space does not take all name the key.
SpaceSpec parse_spec_file(const std::string& path);
SpaceSpec parse_spec_text(const std::string& text, const std::string& source_name);
std::string spec_to_toml(const SpaceSpec& spec);

}  // namespace spacemesh
