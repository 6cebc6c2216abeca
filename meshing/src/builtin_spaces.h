// Internal: the TetGen-meshed built-in spaces (flat, blackhole, wormhole, hypercone, expr,
// surfaces) as a chart domain, an embedding, boundary names and a default resolution.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/domain.h"
#include "spacemesh/meshing/embedding.h"
#include "spacemesh/meshing/metric.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh {

struct SpherePlan {
  int32_t boundary_id;
  double chart_radius;  // radius of the sphere in the chart
  double areal_radius;  // radius of the sphere it becomes in R^4 (sets its subdivision level)
  bool hole = false;    // the domain lies outside this sphere (the inner sphere of a shell)
};

struct BuiltinSpace {
  Domain domain;
  Embedding embedding;
  // Set for a metric space: the chart metric, from which the edge lengths come; `embedding` is
  // then unset and the mesh has no R^4 positions.
  Metric metric;
  std::vector<std::string> boundary_names;   // by boundary id
  std::vector<SpherePlan> spheres;           // boundaries that lie on chart spheres
  Resolution resolution;                     // the spec's, with the space's defaults filled in
  std::map<std::string, double> parameters;  // resolved parameters, defaults included
  std::string chart;                         // description for metadata
};

BuiltinSpace resolve_builtin_space(const SpaceSpec& spec);

}  // namespace spacemesh
