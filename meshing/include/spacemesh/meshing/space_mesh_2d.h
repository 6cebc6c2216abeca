// Two-dimensional space-meshes: triangle meshes over a planar chart, embedded in R^3 (issue 16;
// dissertation §3.5.1 and §4.2). The generator and the checks hold the mesh in OpenMesh (a TriMesh
// whose points are the R^3 embedding, with the chart position as a vertex property); this header
// exposes plain arrays only, so no caller sees OpenMesh or CGAL.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "spacemesh/meshing/surface.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

using Vec2 = std::array<double, 2>;

struct SpaceMesh2D {
  std::vector<Vec2> chart;      // chart position of each vertex
  std::vector<Vec3> embedding;  // its R^3 position
  // Vertex indices, counter-clockwise in the chart. Edge e of a triangle runs from vertex e to
  // vertex (e + 1) % 3.
  std::vector<std::array<int32_t, 3>> triangles;
  // Per triangle and edge: the boundary id of edge e, or -1 for an interior edge.
  std::vector<std::array<int32_t, 3>> edge_boundary;
  std::vector<std::string> boundary_names;  // indexed by boundary id
  std::string space;                        // "flat", "blackhole"
  std::map<std::string, double> parameters;
  double max_edge = 0;  // the resolution it was generated with (R^3 edge length)
  // Chart periods (the torus): a chart coordinate with a period P > 0 is defined modulo P, and the
  // mesh is glued across the seam (the seam's vertices are shared), so the stored chart position
  // of each vertex lies in the fundamental domain [0, P) and a triangle across the seam has
  // corners a period apart. 0: not periodic.
  Vec2 period{0, 0};
  // The smooth surface at each vertex, for the smooth geodesic model and launch (both empty when
  // unknown: an imported surface, an older file). normals: the unit normal, oriented as the
  // triangles' winding (NaN where the surface has none: the cone's apex). jacobians: the R^3
  // images of the chart axes, d embedding / dx and / dy (NaN where unbounded: Flamm's horizon).
  // Generated spaces carry both, exact from the space's definition.
  std::vector<Vec3> normals;
  std::vector<std::array<Vec3, 2>> jacobians;
};

// p moved by whole periods to the copy nearest `near` (unchanged in a non-periodic coordinate):
// the chart corners of a triangle across the seam, unwrapped to lie together.
inline Vec2 unwrap_chart_2d(const SpaceMesh2D& mesh, Vec2 p, const Vec2& near) {
  for (int d = 0; d < 2; ++d)
    if (mesh.period[d] > 0) p[d] -= mesh.period[d] * std::round((p[d] - near[d]) / mesh.period[d]);
  return p;
}

// p in the fundamental domain [0, P) of each periodic coordinate.
inline Vec2 wrap_chart_2d(const SpaceMesh2D& mesh, Vec2 p) {
  for (int d = 0; d < 2; ++d)
    if (mesh.period[d] > 0) {
      p[d] -= mesh.period[d] * std::floor(p[d] / mesh.period[d]);
      if (p[d] >= mesh.period[d]) p[d] = 0;  // -tiny wraps to P in floating point
    }
  return p;
}

// Whether the mesh has a chart. Every generated space has one; an imported surface (space
// "surface") has none: its chart positions are all zero, its points are located in R^3 and its
// directions are R^3 tangents.
inline bool has_chart_2d(const SpaceMesh2D& mesh) {
  return mesh.space != "surface";
}

// What `generate --dim 2` builds.
//   flat:      z = 0 over a disc (domain "disc:R", default "disc:1") or a box
//              ("box:X0,Y0,X1,Y1"); one boundary "outer".
//   blackhole: Flamm's paraboloid z = 2 sqrt(rs (r - rs)) over the annulus r_in <= r <= r_out
//              (rs = 1, r_in = rs, r_out = 10 rs by default); boundaries "outer" (0), "inner" (1).
//   wormhole:  both sheets of Flamm's paraboloid as one surface (the equatorial plane of the 3D
//              wormhole), in the isotropic chart: chart radius rho, areal radius
//              r = rho (1 + rs / (4 rho))^2, height w = 2 sqrt(rs) (sqrt(rho) - rs / (4
//              sqrt(rho))), negative on sheet B. The throat is the circle rho = rs / 4, and rho ->
//              rs^2 / (16 rho) swaps the sheets. Parameters rs (1) and r_out (10 rs, the areal
//              radius of both mouths); boundaries "mouth_a" (0, sheet A) and "mouth_b" (1, sheet
//              B).
//   hypercone: the cone z = k r over a disc (r_in = 0: the apex is a vertex) or an annulus
//              (k = 1, r_in = 0, r_out = 1 by default); boundaries "outer" (0), "inner" (1).
//   expr:      z = f(x, y) over a disc, an annulus or a box (domain "disc:R", default "disc:1",
//              "annulus:R0,R1" or "box:X0,Y0,X1,Y1"), f a muparser expression in x, y, r = |(x, y)|
//              and the parameters (any names); boundaries "outer" (0) and, for an annulus,
//              "inner" (1).
//   torus:     the torus of revolution with radii R and a (3 and 1 by default) over the periodic
//              chart (u, v) in [0, 2 pi)^2, embedded at ((R + a cos v) cos u, (R + a cos v) sin u,
//              a sin v): v = 0 is the outer equator, v = pi the inner one. No boundary.
struct Space2DOptions {
  std::string space;
  std::map<std::string, double> parameters;  // rs, r_in, r_out; unknown names are refused
  std::string domain;                        // flat and expr; empty: disc:1
  std::string expression;                    // expr: z = f(x, y) (muparser)
  double max_edge = 0;                       // R^3 edge bound; 0: the space's default
};

// Meshes the chart domain with CGAL's constrained Delaunay mesher (boundary circles discretised
// at the edge size), with a size criterion measured on the lifted triangle: a triangle is refined
// while one of its edges is longer than max_edge in R^3. Throws Error (parameters named as in
// Space2DOptions) for an unknown space, bad parameters or a bad domain.
SpaceMesh2D generate_space_2d(const Space2DOptions& options);

// The `surface` space: an imported triangle surface (read_surface in io) is the 2D space-mesh
// itself. Its triangles are the cells, with their R^3 edge lengths as the metric, in the file's
// winding; there is no chart (has_chart_2d is false). Open surfaces are allowed: every border
// edge gets boundary id 0, "boundary". Vertices that no face uses are dropped. Throws Error naming
// surface.source for a surface with no faces, a degenerate face (a repeated vertex, or an area
// below 1e-10 times its longest edge squared, the check's bound), an edge in more than two faces,
// a vertex where two fans meet, and faces that do not agree on their orientation (a flipped face,
// or a non-orientable surface such as a Moebius strip).
SpaceMesh2D surface_space_2d(const TriangleSurface& surface);

// The names generate_space_2d knows, for messages and help.
std::vector<std::string> space_2d_names();

struct Check2DItem {
  std::string name;  // "manifold", "orientation", ...
  bool passed = true;
  std::string detail;  // what failed, naming the triangle / edge / vertex
};

struct Check2DReport {
  std::vector<Check2DItem> items;
  int boundary_loops = 0;
  bool passed() const;
  std::string summary() const;  // one line per check
};

// Every validity check of a 2D space-mesh: indices in range, manifoldness (every edge in at most
// two triangles, every vertex link one path or one cycle, as OpenMesh's half-edge structure
// requires), consistent orientation (neighbours traverse their shared edge in opposite senses; a
// Möbius strip fails here), positive chart orientation, non-degenerate triangles in R^3, boundary
// loops counted and every boundary edge carrying a boundary id.
Check2DReport check_space_mesh_2d(const SpaceMesh2D& mesh);

// Per triangle and edge: the neighbouring triangle across edge e, or -1 on the boundary. Requires
// a manifold, consistently oriented mesh (check first); throws Error otherwise.
std::vector<std::array<int32_t, 3>> triangle_neighbours_2d(const SpaceMesh2D& mesh);

}  // namespace spacemesh
