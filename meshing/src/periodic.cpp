#include "spacemesh/meshing/periodic.h"

#include <algorithm>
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

int parse_twist(const std::string& text, const std::string& field) {
  if (text.empty()) return 0;
  if (text == "z:90") return 1;
  if (text == "z:180") return 2;
  if (text == "z:270" || text == "z:-90") return 3;
  throw Error(field + " must be z:90, z:180, z:270 or z:-90 (a turn of the glued z faces), got '" +
              text + "'");
}

void require_twist_fits(const Domain& box, const std::array<bool, 3>& periodic, int quarter_turns) {
  if (quarter_turns == 0) return;
  if (!periodic[2]) throw Error("twist turns the glued z faces, so periodic must include z");
  if (quarter_turns % 2 == 0) return;
  const double lx = box.box_max[0] - box.box_min[0], ly = box.box_max[1] - box.box_min[1];
  if (!(std::abs(lx - ly) <= 1e-9 * std::max(lx, ly))) {
    std::ostringstream s;
    s << "a quarter-turn twist needs a box square in x and y, got " << lx << " by " << ly << " ("
      << format_domain(box) << ")";
    throw Error(s.str());
  }
  if (periodic[0] != periodic[1])
    throw Error(
        "a quarter-turn twist carries the x faces onto the y faces, so periodic must glue "
        "both x and y or neither (z or xyz)");
}

Vec3 glued_chart_image(const Domain& box, const std::array<bool, 3>& periodic, int quarter_turns,
                       const Vec3& p) {
  double size = 0;
  for (int axis = 0; axis < 3; ++axis) size = std::max(size, box.box_max[axis] - box.box_min[axis]);
  const double tolerance = 1e-9 * size;
  auto on_far_face = [&](const Vec3& q, int axis) {
    return periodic[axis] && std::abs(q[axis] - box.box_max[axis]) <= tolerance;
  };
  Vec3 image = p;
  if (on_far_face(image, 2)) {
    const double cx = 0.5 * (box.box_min[0] + box.box_max[0]);
    const double cy = 0.5 * (box.box_min[1] + box.box_max[1]);
    const double dx = p[0] - cx, dy = p[1] - cy;
    switch (quarter_turns % 4) {
      case 1:
        image[0] = cx - dy, image[1] = cy + dx;
        break;
      case 2:
        image[0] = cx - dx, image[1] = cy - dy;
        break;
      case 3:
        image[0] = cx + dy, image[1] = cy - dx;
        break;
      default:
        break;
    }
    image[2] = box.box_min[2];
  }
  for (int axis = 0; axis < 2; ++axis)
    if (on_far_face(image, axis)) image[axis] = box.box_min[axis];
  return image;
}

std::array<int, 3> periodic_grid_cells(const Domain& box, const std::array<bool, 3>& periodic,
                                       double max_volume, double max_edge, int quarter_turns) {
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
    // The Union Jack pattern of a twisted grid turns onto itself only with an even count.
    if (quarter_turns != 0 && axis < 2) cells[axis] += cells[axis] % 2;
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
                            const std::array<int, 3>& cells, int quarter_turns) {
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
        // The representative, by glued_chart_image's rule in grid indices: the top face turned
        // onto the bottom one (about the centre line, so (i, j) -> (nx - j, i) for a quarter turn
        // of the square grid), then the far x and y faces onto the near ones.
        int g[3] = {i, j, k};
        if (periodic[2] && k == nz) {
          const int turned[4][2] = {{i, j}, {nx - j, i}, {nx - i, ny - j}, {j, ny - i}};
          g[0] = turned[quarter_turns % 4][0];
          g[1] = turned[quarter_turns % 4][1];
          g[2] = 0;
        }
        for (int axis = 0; axis < 2; ++axis)
          if (periodic[axis] && g[axis] == cells[axis]) g[axis] = 0;
        mesh.glued_vertex[id(i, j, k)] = id(g[0], g[1], g[2]);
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
          // The path in the cell's own corner offsets (0 or 1 per axis), mirrored along each
          // axis where a twisted grid's cell index is odd.
          const int base[3] = {i, j, k};
          bool mirrored[3];
          for (int axis = 0; axis < 3; ++axis)
            mirrored[axis] = quarter_turns != 0 && base[axis] % 2 == 1;
          int offset[3] = {0, 0, 0};
          auto corner_id = [&] {
            int c[3];
            for (int axis = 0; axis < 3; ++axis)
              c[axis] = base[axis] + (mirrored[axis] ? 1 - offset[axis] : offset[axis]);
            return id(c[0], c[1], c[2]);
          };
          Tet tet{};
          tet[0] = corner_id();
          for (int step = 0; step < 3; ++step) {
            offset[order[step]] = 1;
            tet[step + 1] = corner_id();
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
