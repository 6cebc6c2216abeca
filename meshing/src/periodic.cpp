#include "spacemesh/meshing/periodic.h"

#include <cmath>
#include <sstream>

#include "spacemesh/util/error.h"

namespace spacemesh {

std::array<bool, 3> parse_periodic_axes(const std::string& text, const std::string& field) {
  static const char* kAccepted[] = {"x", "y", "z", "xy", "xz", "yz", "xyz"};
  for (const char* accepted : kAccepted)
    if (text == accepted)
      return {text.find('x') != std::string::npos, text.find('y') != std::string::npos,
              text.find('z') != std::string::npos};
  throw Error(field + " must be one of x, y, z, xy, xz, yz, xyz, got '" + text + "'");
}

std::array<int, 3> periodic_grid_cells(const Domain& box, const std::array<bool, 3>& periodic,
                                       double max_volume, double max_edge) {
  if (box.kind != Domain::Kind::kBox)
    throw Error("periodic needs a box domain (box:x0,y0,z0,x1,y1,z1), got " + format_domain(box));
  double side = INFINITY;
  if (max_volume > 0) side = std::cbrt(6 * max_volume);  // a Kuhn tet is a sixth of its cell
  if (max_edge > 0) side = std::min(side, max_edge / std::sqrt(3.0));
  if (!std::isfinite(side)) throw Error("periodic needs a mesh size (max_volume or max_edge)");
  std::array<int, 3> cells{};
  const char* names = "xyz";
  for (int axis = 0; axis < 3; ++axis) {
    const double length = box.box_max[axis] - box.box_min[axis];
    const double n = std::ceil(length / side - 1e-9);
    if (!(n < 1e6)) throw Error("periodic grid would have over a million cells per axis");
    cells[axis] = std::max(1, static_cast<int>(n));
    if (periodic[axis] && cells[axis] < 3) {
      std::ostringstream s;
      s << "periodic box too small for the mesh size: along " << names[axis] << " it is " << length
        << " long, which at cells of at most " << side << " gives " << cells[axis] << " cell"
        << (cells[axis] == 1 ? "" : "s")
        << "; a glued axis needs at least 3 (use a smaller max_edge or max_volume)";
      throw Error(s.str());
    }
  }
  return cells;
}

SpaceMesh periodic_box_mesh(const Domain& box, const std::array<bool, 3>& periodic,
                            const std::array<int, 3>& cells) {
  const int nx = cells[0], ny = cells[1], nz = cells[2];
  auto id = [&](int i, int j, int k) {
    return static_cast<int32_t>((k * (ny + 1) + j) * (nx + 1) + i);
  };
  SpaceMesh mesh;
  const size_t vertex_count = static_cast<size_t>(nx + 1) * (ny + 1) * (nz + 1);
  mesh.chart.resize(vertex_count);
  mesh.glued_vertex.resize(vertex_count);
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int index[3] = {i, j, k};
        Vec3 p{};
        for (int axis = 0; axis < 3; ++axis) {
          // The last grid line is the box's far face itself, not a sum that rounds near it.
          const double t = static_cast<double>(index[axis]) / cells[axis];
          p[axis] = index[axis] == cells[axis]
                        ? box.box_max[axis]
                        : box.box_min[axis] + t * (box.box_max[axis] - box.box_min[axis]);
        }
        mesh.chart[id(i, j, k)] = p;
        mesh.glued_vertex[id(i, j, k)] =
            id(periodic[0] && i == nx ? 0 : i, periodic[1] && j == ny ? 0 : j,
               periodic[2] && k == nz ? 0 : k);
      }
  // Kuhn's six tets of the cell at (i, j, k): the monotone paths from its lowest to its highest
  // corner, one per order of the axes.
  static const int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  mesh.tets.reserve(static_cast<size_t>(nx) * ny * nz * 6);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& order : kOrders) {
          int corner[3] = {i, j, k};
          Tet tet{};
          tet[0] = id(corner[0], corner[1], corner[2]);
          for (int step = 0; step < 3; ++step) {
            ++corner[order[step]];
            tet[step + 1] = id(corner[0], corner[1], corner[2]);
          }
          mesh.tets.push_back(tet);
        }
  orient_tets_positively(mesh);
  compute_neighbors(mesh);
  mesh.boundary_names = {"outer"};
  rebuild_boundary_faces(mesh, 0);
  return mesh;
}

}  // namespace spacemesh
