// Mesh validity checks. Each check counts its violations and keeps the first offenders by id.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

struct CheckResult {
  std::string name;         // e.g. "chart_orientation"
  std::string description;  // what it verifies
  bool applicable = true;   // e.g. prism splits only for meshes built from prisms
  size_t violations = 0;
  std::vector<int64_t> first_offenders;  // tet, face, vertex or prism ids (see `offender_kind`)
  std::string offender_kind;             // "tet", "face", "vertex", "edge", "prism"
  std::string note;                      // e.g. which orientation mode was used
  bool passed() const { return violations == 0; }
};

// The vertex_normals check's bound on the angle between a vertex normal and the mesh's normal
// there (the 3-volume-weighted mean of the R^4 normals of the tets around it). One tet's normal
// is off the smooth one by about its size times the curvature, up to 103 deg on the default
// black hole; the mean stays within 19 deg on the built-in spaces (README, "Checks"), while a
// flipped normal (180 deg) or a garbage one (about 90 deg) exceeds the bound.
inline constexpr double kMaxNormalFacetAngleDeg = 30.0;

struct CheckOptions {
  double min_relative_volume = 1e-8;  // R^4 volume / (rms edge)^3, normalised so regular = 1
  size_t max_offenders = 10;
};

struct CheckReport {
  std::vector<CheckResult> results;
  double seconds = 0;
  bool passed() const;
  std::string summary() const;  // human-readable, one line per check
};

CheckReport check_mesh(const SpaceMesh& mesh, const CheckOptions& options = {});

}  // namespace spacemesh
