// Internal: the table of space definitions behind list_spaces(). Each entry states a space's
// description, parameters with their defaults, and how it is built: a TetGen space by its chart
// domain and embedding (builtin_spaces.cpp), an extrusion recipe by its modelling sequence
// (extrude_recipes.cpp). Help text, spec checking, parameter defaulting, generate_space's dispatch
// and memory estimate, and the bench's fidelity tables all read this table.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "builtin_spaces.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh {

using ParameterValues = std::map<std::string, double>;

// Steps, spacing and generator level of an extrusion, after the recipe's defaults are applied.
struct ExtrusionResolution {
  int steps = 0;
  std::string spacing;
  int subdivisions = 0;
};

// An extrusion recipe's defaults and the range of its generator level.
struct ExtrusionDefaults {
  ExtrusionResolution resolution;
  int min_subdivisions = 0;
  int max_subdivisions = 6;
  std::string subdivision_meaning;  // what the level counts, for messages
};

// What an extrusion builder receives: everything resolved and range-checked except the
// recipe's own parameter constraints, which the builder checks.
struct RecipeInput {
  const SpaceInfo& info;
  const ParameterValues& parameters;  // every parameter, defaults included
  const ExtrusionResolution& resolution;
  const GenerateOptions& options;
};

// The chart domain, embedding, boundaries and default resolution of a TetGen space. `resolution`
// holds the spec's resolution on entry; builders fill in the space's defaults.
using ChartSpaceBuilder =
    std::function<void(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& space)>;
using RecipeBuilder = std::function<SpaceMesh(const RecipeInput& input)>;
// Tets a recipe will make, estimated before it allocates anything large.
using RecipeTetEstimate =
    std::function<double(const ParameterValues& values, const ExtrusionResolution& resolution)>;

struct SpaceDefinition {
  SpaceInfo info;
  // Expression spaces take any parameter name (the expressions use them); others reject names
  // outside info.parameters.
  bool free_parameters = false;
  ChartSpaceBuilder chart_space;  // set for TetGen spaces
  // Set for extrusion recipes: defaults, builder and tet estimate.
  std::optional<ExtrusionDefaults> extrusion;
  RecipeBuilder extrude;
  RecipeTetEstimate estimate_tets;

  bool is_recipe() const { return extrusion.has_value(); }
};

const std::vector<SpaceDefinition>& space_definitions();
const SpaceDefinition& space_definition(const std::string& name);  // throws for unknown names

// The spec's parameters over the definition's defaults. Unknown names (for spaces without free
// parameters) and non-finite values are refused, naming the parameter.
ParameterValues resolve_parameters(const SpaceSpec& spec, const SpaceDefinition& definition);
// The spec's steps, spacing and subdivisions over the recipe's defaults, range-checked.
ExtrusionResolution resolve_extrusion_resolution(const SpaceSpec& spec,
                                                 const SpaceDefinition& definition);

// The builders the table names.
void flat_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& space);
void metric_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& space);
void hyperbolic_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                            BuiltinSpace& space);
void spherical_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                           BuiltinSpace& space);
void ellis_chart_space(const SpaceSpec& spec, const ParameterValues& values, BuiltinSpace& space);
void kerr_slice_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                            BuiltinSpace& space);
// Kerr's outer horizon r_+ = M + sqrt(M^2 - a^2) (M = rs/2), and kerr-slice's inner radius when
// r_in is not given: kKerrSliceInnerMargin r_+, outside the horizon where the Boyer-Lindquist
// g_rr is infinite.
inline constexpr double kKerrSliceInnerMargin = 1.1;
double kerr_outer_horizon(double rs, double a);
double kerr_slice_default_r_in(double rs, double a);
void blackhole_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                           BuiltinSpace& space);
void blackhole_isotropic_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                                     BuiltinSpace& space);
void wormhole_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                          BuiltinSpace& space);
void hypercone_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                           BuiltinSpace& space);
void expression_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                            BuiltinSpace& space);
void surfaces_chart_space(const SpaceSpec& spec, const ParameterValues& values,
                          BuiltinSpace& space);

SpaceMesh extrude_blackhole(const RecipeInput& input);
SpaceMesh extrude_wormhole(const RecipeInput& input);
SpaceMesh extrude_cubic_wormhole(const RecipeInput& input);
SpaceMesh extrude_hypercone(const RecipeInput& input);

// Tets of an extrusion whose generator is an icosphere: 20 4^level triangles, `sheets` extrusions
// of `steps` layers, three tets per prism.
double icosphere_recipe_tets(int sheets, const ExtrusionResolution& resolution);
double cubic_wormhole_tets(const ParameterValues& values, const ExtrusionResolution& resolution);

}  // namespace spacemesh
