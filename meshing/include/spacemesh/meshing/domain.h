// Chart domains: the 3D regions that TetGen tetrahedralizes.
#pragma once

#include <string>
#include <vector>

#include "spacemesh/meshing/space_mesh.h"
#include "spacemesh/meshing/surface.h"

namespace spacemesh {

struct Domain {
  enum class Kind { kBox, kBall, kShell, kSurfaces };
  Kind kind = Kind::kBox;
  Vec3 box_min{-1, -1, -1};
  Vec3 box_max{1, 1, 1};
  double inner_radius = 0;  // shell only
  double outer_radius = 1;  // ball and shell
  // kSurfaces: the outer surface and the holes, already loaded (see io/surface_io.h).
  std::vector<std::string> surface_files;  // [0] = outer, rest = inner
  std::vector<TriangleSurface> surfaces;   // the same order
};

// Parses "box:x0,y0,z0,x1,y1,z1", "ball:R" or "shell:R0,R1". Throws Error naming `field`.
Domain parse_domain(const std::string& text, const std::string& field = "domain");
std::string format_domain(const Domain& domain);

}  // namespace spacemesh
