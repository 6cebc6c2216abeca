// The CGAL corner: exact predicates and Polygon_mesh_processing behind plain types.
#include "cgal_adapter.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "spacemesh/meshing/surface.h"
#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::vector<std::vector<std::size_t>> to_polygons(const std::vector<Tri>& faces) {
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(faces.size());
  for (const Tri& f : faces)
    polygons.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                        static_cast<std::size_t>(f[2])});
  return polygons;
}

std::vector<Point> to_points(const std::vector<Vec3>& v) {
  std::vector<Point> pts;
  pts.reserve(v.size());
  for (const Vec3& p : v) pts.emplace_back(p[0], p[1], p[2]);
  return pts;
}

// Builds a Surface_mesh when the soup is a valid polygon mesh; false otherwise.
bool build_mesh(const TriangleSurface& s, Mesh& mesh) {
  auto polygons = to_polygons(s.faces);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) return false;
  PMP::polygon_soup_to_polygon_mesh(to_points(s.vertices), polygons, mesh);
  return true;
}

}  // namespace

namespace cgal {

std::vector<int8_t> exact_tet_orientations(const std::vector<Vec3>& chart,
                                           const std::vector<Tet>& tets) {
  std::vector<int8_t> signs(tets.size());
  exact_tet_orientations(chart, tets.data(), tets.size(), signs.data());
  return signs;
}

void exact_tet_orientations(const std::vector<Vec3>& chart, const Tet* tets, size_t count,
                            int8_t* signs) {
  // CGAL's sign convention, calibrated on the unit tet, which is positive for VTK.
  const CGAL::Orientation positive =
      CGAL::orientation(Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1));
  for (size_t t = 0; t < count; ++t) {
    const Tet& v = tets[t];
    auto P = [&](int k) { return Point(chart[v[k]][0], chart[v[k]][1], chart[v[k]][2]); };
    const CGAL::Orientation o = CGAL::orientation(P(0), P(1), P(2), P(3));
    signs[t] = o == CGAL::COPLANAR ? 0 : (o == positive ? 1 : -1);
  }
}

bool is_polygon_mesh_soup(const std::vector<Tri>& faces) {
  return !faces.empty() && PMP::is_polygon_soup_a_polygon_mesh(to_polygons(faces));
}

}  // namespace cgal

SurfaceReport check_surface(const TriangleSurface& surface) {
  SurfaceReport report;
  if (surface.faces.empty() || surface.vertices.empty()) {
    report.empty = true;
    report.closed = false;
    return report;
  }
  for (const Tri& f : surface.faces)
    for (int32_t v : f)
      if (v < 0 || static_cast<size_t>(v) >= surface.vertices.size()) {
        report.empty = true;  // unusable; describe() says so
        return report;
      }
  // Edge use counts give the offending faces; CGAL decides orientation and manifoldness.
  std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> edge_faces;
  for (size_t f = 0; f < surface.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::pair<int32_t, int32_t> e =
          std::minmax(surface.faces[f][k], surface.faces[f][(k + 1) % 3]);
      edge_faces[e].push_back(static_cast<int32_t>(f));
    }
  // Whether face f runs along edge (a, b) from a to b.
  auto runs_forward = [&](int32_t f, int32_t a, int32_t b) {
    const Tri& t = surface.faces[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
  };
  std::map<int32_t, int> misoriented_count;
  for (const auto& [edge, faces] : edge_faces) {
    if (faces.size() == 2 && runs_forward(faces[0], edge.first, edge.second) ==
                                 runs_forward(faces[1], edge.first, edge.second)) {
      report.consistently_oriented = false;
      ++misoriented_count[faces[0]];
      ++misoriented_count[faces[1]];
    }
    if (faces.size() == 1) {
      report.closed = false;
      report.border_faces.push_back(faces[0]);
    } else if (faces.size() > 2) {
      report.manifold = false;
      report.non_manifold_faces.insert(report.non_manifold_faces.end(), faces.begin(), faces.end());
    }
  }
  auto unique_sorted = [](std::vector<int32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  unique_sorted(report.border_faces);
  unique_sorted(report.non_manifold_faces);
  for (const auto& [face, count] : misoriented_count) report.misoriented_faces.push_back(face);
  std::stable_sort(
      report.misoriented_faces.begin(), report.misoriented_faces.end(),
      [&](int32_t a, int32_t b) { return misoriented_count.at(a) > misoriented_count.at(b); });
  if (!report.consistently_oriented) return report;
  Mesh mesh;
  if (!build_mesh(surface, mesh)) {
    // Consistently oriented, so CGAL refused a non-manifold vertex (two fans meeting at a point).
    report.manifold = false;
    return report;
  }
  if (!CGAL::is_closed(mesh)) report.closed = false;
  if (!report.closed || !report.manifold) return report;
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  // polygon_soup_to_polygon_mesh keeps the soup's face order, so indices map back directly.
  for (const auto& [a, b] : pairs)
    report.intersecting_pairs.emplace_back(static_cast<int32_t>(a.idx()),
                                           static_cast<int32_t>(b.idx()));
  report.self_intersecting = !pairs.empty();
  return report;
}

std::string SurfaceReport::describe() const {
  std::ostringstream s;
  auto list = [&](const std::vector<int32_t>& ids) {
    for (size_t i = 0; i < ids.size() && i < 10; ++i) s << (i ? ", " : "") << ids[i];
    if (ids.size() > 10) s << ", ... (" << ids.size() << " in all)";
  };
  if (empty) {
    s << "the surface is empty or has faces with invalid vertex indices";
    return s.str();
  }
  if (!closed) {
    s << "the surface is open";
    if (!border_faces.empty()) {
      s << "; faces on its border: ";
      list(border_faces);
    }
    s << ". ";
  }
  if (!consistently_oriented) {
    s << "the surface is inconsistently oriented: neighbouring faces traverse a shared edge the "
         "same way; faces (the most often involved, a flipped one, first): ";
    list(misoriented_faces);
    s << ". ";
  }
  if (!manifold) {
    s << "the surface is non-manifold";
    if (!non_manifold_faces.empty()) {
      s << "; faces on edges shared by more than two faces: ";
      list(non_manifold_faces);
    } else {
      s << " (faces meeting only at a vertex)";
    }
    s << ". ";
  }
  if (self_intersecting) {
    s << "the surface intersects itself; intersecting face pairs: ";
    for (size_t i = 0; i < intersecting_pairs.size() && i < 10; ++i)
      s << (i ? ", " : "") << "(" << intersecting_pairs[i].first << ","
        << intersecting_pairs[i].second << ")";
    if (intersecting_pairs.size() > 10) s << ", ... (" << intersecting_pairs.size() << " in all)";
    s << ". ";
  }
  std::string out = s.str();
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

bool surface_inside(const TriangleSurface& inner, const TriangleSurface& outer) {
  Mesh outer_mesh, inner_mesh;
  if (!build_mesh(outer, outer_mesh) || !build_mesh(inner, inner_mesh)) return false;
  CGAL::Side_of_triangle_mesh<Mesh, Kernel> side(outer_mesh);
  for (const Vec3& p : inner.vertices)
    if (side(Point(p[0], p[1], p[2])) != CGAL::ON_BOUNDED_SIDE) return false;
  return !PMP::do_intersect(inner_mesh, outer_mesh);
}

bool surfaces_intersect(const TriangleSurface& a, const TriangleSurface& b) {
  Mesh a_mesh, b_mesh;
  if (!build_mesh(a, a_mesh) || !build_mesh(b, b_mesh)) return true;
  return PMP::do_intersect(a_mesh, b_mesh);
}

Vec3 interior_point(const TriangleSurface& surface) {
  Mesh mesh;
  if (!build_mesh(surface, mesh)) throw Error(surface.source + ": not a closed surface");
  CGAL::Side_of_triangle_mesh<Mesh, Kernel> side(mesh);
  // Step inward from face centroids along the inward normal by a fraction of the face size.
  const bool outward = PMP::is_outward_oriented(mesh);
  for (const Tri& f : surface.faces) {
    const Vec3& a = surface.vertices[f[0]];
    const Vec3& b = surface.vertices[f[1]];
    const Vec3& c = surface.vertices[f[2]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    double n[3] = {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0)) continue;
    const double size = std::sqrt(len);
    for (double scale : {1e-3, 1e-2, 1e-1}) {
      const double step = (outward ? -1.0 : 1.0) * scale * size / len;
      const Vec3 p{(a[0] + b[0] + c[0]) / 3 + step * n[0], (a[1] + b[1] + c[1]) / 3 + step * n[1],
                   (a[2] + b[2] + c[2]) / 3 + step * n[2]};
      if (side(Point(p[0], p[1], p[2])) == CGAL::ON_BOUNDED_SIDE) return p;
    }
  }
  throw Error(surface.source + ": could not find a point inside the surface");
}

}  // namespace spacemesh
