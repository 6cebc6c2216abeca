// The half-face extrusion model: generators, schedules, extrusion, welding, lone-geometry removal
// and triangulation into a SpaceMesh.
#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <unordered_map>

#include "spacemesh/meshing/extrude.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

int32_t ExtrusionModel::add_vertex(const Vec4& position, const Vec3& chart_point) {
  positions.push_back(position);
  chart.push_back(chart_point);
  return static_cast<int32_t>(positions.size() - 1);
}

// ---------------------------------------------------------------------------------------------
// Generators

ExtrusionModel model_from_surface(const TriangleSurface& surface) {
  ExtrusionModel model;
  for (const Vec3& p : surface.vertices) model.add_vertex({p[0], p[1], p[2], 0}, p);
  const auto n = static_cast<int32_t>(surface.vertices.size());
  for (size_t f = 0; f < surface.faces.size(); ++f) {
    const Tri& tri = surface.faces[f];
    for (int32_t v : tri)
      if (v < 0 || v >= n)
        throw Error("surface " + surface.source + ": face " + std::to_string(f) + " names vertex " +
                    std::to_string(v) + " of " + std::to_string(n));
    ModelFace face;
    face.vertices = {tri[0], tri[1], tri[2], kNoIndex};
    model.faces.push_back(face);
  }
  return model;
}

ExtrusionModel make_icosphere_model(double radius, int subdivisions) {
  return model_from_surface(make_icosphere(radius, subdivisions));
}

ExtrusionModel make_cube_model(double half_size, int cells_per_side) {
  if (!(half_size > 0)) throw Error("cube half size must be > 0, got " + std::to_string(half_size));
  return model_from_surface(make_box_surface({-half_size, -half_size, -half_size},
                                             {half_size, half_size, half_size}, cells_per_side));
}

Polyline make_circle(double radius, int segments) {
  if (!(radius > 0)) throw Error("circle radius must be > 0, got " + std::to_string(radius));
  if (segments < 3)
    throw Error("a circle needs at least 3 segments, got " + std::to_string(segments));
  Polyline circle;
  for (int i = 0; i < segments; ++i) {
    const double angle = 2 * M_PI * i / segments;
    circle.points.push_back({radius * std::cos(angle), radius * std::sin(angle), 0, 0});
    circle.edges.push_back({i, (i + 1) % segments});
  }
  return circle;
}

std::vector<int32_t> lone_faces(const ExtrusionModel& model) {
  std::vector<int32_t> ids;
  for (size_t f = 0; f < model.faces.size(); ++f)
    if (model.faces[f].cell == kNoIndex) ids.push_back(static_cast<int32_t>(f));
  return ids;
}

// ---------------------------------------------------------------------------------------------
// Schedules and offsets

namespace {

// A muparser expression with its own variables, shared by the copies of a std::function.
struct CompiledExpression {
  double r = 0, t = 0;
  mu::Parser parser;
  std::string label, text;
};

std::shared_ptr<CompiledExpression> compile(const std::string& label, const std::string& text,
                                            const std::vector<std::string>& variables,
                                            const std::map<std::string, double>& parameters) {
  auto e = std::make_shared<CompiledExpression>();
  e->label = label;
  e->text = text;
  try {
    for (const std::string& v : variables) {
      for (const auto& kv : parameters)
        if (kv.first == v)
          throw Error(label + " expression: parameter '" + v +
                      "' would hide the variable of that name");
      e->parser.DefineVar(v, v == "r" ? &e->r : &e->t);
    }
    e->parser.DefineConst("pi", M_PI);
    for (const auto& [name, value] : parameters) e->parser.DefineConst(name, value);
    e->parser.SetExpr(text);
    e->parser.Eval();  // parse now so that syntax errors surface before any vertex is made
  } catch (mu::Parser::exception_type& err) {
    std::ostringstream msg;
    msg << label << " expression \"" << text << "\": " << err.GetMsg();
    if (err.GetPos() >= 0 && err.GetPos() <= static_cast<int>(text.size()))
      msg << " at position " << err.GetPos() + 1;
    msg << "; variables are";
    for (const std::string& v : variables) msg << " " << v;
    throw Error(msg.str());
  }
  return e;
}

double evaluate(CompiledExpression& e) {
  double value = 0;
  try {
    value = e.parser.Eval();
  } catch (mu::Parser::exception_type& err) {
    throw Error(e.label + " expression \"" + e.text + "\": " + err.GetMsg());
  }
  if (!std::isfinite(value)) {
    std::ostringstream msg;
    msg << e.label << " expression \"" << e.text << "\" is not finite at r = " << e.r
        << ", t = " << e.t;
    throw Error(msg.str());
  }
  return value;
}

double step_fraction(double t, StepDensity density) {
  switch (density) {
    case StepDensity::kUniform:
      return t;
    case StepDensity::kDenseAtStart:
      return t * t;
    case StepDensity::kDenseAtEnd:
      return 1 - (1 - t) * (1 - t);
  }
  return t;
}

}  // namespace

ScaleSchedule linear_scale(double final_scale) {
  return quadratic_scale(final_scale, StepDensity::kUniform);
}

ScaleSchedule quadratic_scale(double final_scale, StepDensity density) {
  if (!(final_scale >= 0) || !std::isfinite(final_scale))
    throw Error("final scale must be finite and >= 0, got " + std::to_string(final_scale));
  return [final_scale, density](double t) {
    return 1 + (final_scale - 1) * step_fraction(t, density);
  };
}

ScaleSchedule expression_scale(const std::string& expression,
                               const std::map<std::string, double>& parameters) {
  auto e = compile("scale", expression, {"t"}, parameters);
  return [e](double t) {
    e->t = t;
    return evaluate(*e);
  };
}

OffsetFunction flamm_offset(double rs, double sign) {
  if (!(rs > 0)) throw Error("Flamm offset needs rs > 0, got " + std::to_string(rs));
  return [rs, sign](double r, double) { return sign * 2 * std::sqrt(rs * std::max(0.0, r - rs)); };
}

OffsetFunction linear_offset(double from, double to) {
  return [from, to](double, double t) { return from + (to - from) * t; };
}

OffsetFunction expression_offset(const std::string& expression,
                                 const std::map<std::string, double>& parameters) {
  auto e = compile("offset", expression, {"r", "t"}, parameters);
  return [e](double r, double t) {
    e->r = r;
    e->t = t;
    return evaluate(*e);
  };
}

ChartRule chart_from_xyz() {
  return [](const Vec3&, const Vec4& p, double) { return Vec3{p[0], p[1], p[2]}; };
}

// ---------------------------------------------------------------------------------------------
// Extrusion

namespace {

Vec4 unit_direction(const Vec4& d) {
  const double n = std::sqrt(dot(d, d));
  if (!(n > 0) || !std::isfinite(n)) throw Error("extrusion direction must be a non-zero vector");
  return {d[0] / n, d[1] / n, d[2] / n, d[3] / n};
}

// Sorted corners, padded with kNoIndex: the identity of a face regardless of orientation.
std::array<int32_t, 4> face_key(const ModelFace& f) {
  std::array<int32_t, 4> key = f.vertices;
  std::sort(key.begin(), key.begin() + f.corner_count());
  return key;
}

struct KeyHash {
  size_t operator()(const std::array<int32_t, 4>& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int32_t v : k) h = (h ^ static_cast<uint32_t>(v)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

// Drops the faces marked in `removed`, renumbering cells' face lists and forgetting pairs
// (callers run update_pairs afterwards).
void compact_faces(ExtrusionModel& model, const std::vector<bool>& removed) {
  std::vector<int32_t> new_id(model.faces.size(), kNoIndex);
  std::vector<ModelFace> kept;
  for (size_t f = 0; f < model.faces.size(); ++f) {
    if (removed[f]) continue;
    new_id[f] = static_cast<int32_t>(kept.size());
    kept.push_back(model.faces[f]);
  }
  for (ModelCell& cell : model.cells) {
    std::array<int32_t, 5> faces{kNoIndex, kNoIndex, kNoIndex, kNoIndex, kNoIndex};
    int n = 0;
    for (int32_t f : cell.faces)
      if (f != kNoIndex && new_id[f] != kNoIndex) faces[n++] = new_id[f];
    cell.faces = faces;
  }
  model.faces = std::move(kept);
}

}  // namespace

Vec4 extruded_position(const Vec4& base, const ExtrudeOptions& options, double t) {
  const Vec4 d = unit_direction(options.direction);
  Vec4 rel;
  for (int c = 0; c < 4; ++c) rel[c] = base[c] - options.center[c];
  const double along = dot(rel, d);
  const double s = options.scale ? options.scale(t) : 1.0;
  Vec4 perp;
  for (int c = 0; c < 4; ++c) perp[c] = s * (rel[c] - along * d[c]);
  const double r = std::sqrt(dot(perp, perp));
  const double h = options.offset ? options.offset(r, t) : along;
  Vec4 q;
  for (int c = 0; c < 4; ++c) q[c] = options.center[c] + perp[c] + h * d[c];
  return q;
}

void update_pairs(ExtrusionModel& model) {
  std::unordered_map<std::array<int32_t, 4>, std::vector<int32_t>, KeyHash> by_key;
  by_key.reserve(model.faces.size());
  for (size_t f = 0; f < model.faces.size(); ++f)
    by_key[face_key(model.faces[f])].push_back(static_cast<int32_t>(f));
  for (ModelFace& f : model.faces) f.pair = kNoIndex;
  for (const auto& [key, ids] : by_key) {
    if (ids.size() > 2)
      throw Error("faces " + std::to_string(ids[0]) + ", " + std::to_string(ids[1]) + " and " +
                  std::to_string(ids[2]) +
                  " have the same vertices: a face can separate at most "
                  "two cells");
    if (ids.size() == 2) {
      model.faces[ids[0]].pair = ids[1];
      model.faces[ids[1]].pair = ids[0];
    }
  }
}

ExtrudeResult extrude_faces(ExtrusionModel& model, const std::vector<int32_t>& faces,
                            const ExtrudeOptions& options) {
  if (options.steps < 1)
    throw Error("extrusion steps must be >= 1, got " + std::to_string(options.steps));
  unit_direction(options.direction);  // validates
  const ChartRule chart_rule = options.chart ? options.chart : chart_from_xyz();
  ExtrudeResult result;
  if (faces.empty()) return result;

  // The base vertices, in order of first use, and each one's id in the current layer.
  std::unordered_map<int32_t, size_t> base_index;
  std::vector<int32_t> base;
  for (int32_t f : faces) {
    if (f < 0 || static_cast<size_t>(f) >= model.faces.size())
      throw Error("extrude: no face " + std::to_string(f));
    const ModelFace& face = model.faces[f];
    if (face.is_quad()) throw Error("extrude: face " + std::to_string(f) + " is a quad");
    if (face.pair != kNoIndex)
      throw Error("extrude: face " + std::to_string(f) +
                  " already has a cell on the side it would be extruded to");
    for (int k = 0; k < 3; ++k)
      if (base_index.emplace(face.vertices[k], base.size()).second)
        base.push_back(face.vertices[k]);
  }
  std::vector<int32_t> previous_layer = base;
  std::vector<int32_t> current_faces(faces.begin(), faces.end());

  for (int step = 1; step <= options.steps; ++step) {
    const double t = static_cast<double>(step) / options.steps;
    std::vector<int32_t> layer(base.size());
    for (size_t i = 0; i < base.size(); ++i) {
      const Vec4 p = extruded_position(model.positions[base[i]], options, t);
      for (double x : p)
        if (!std::isfinite(x))
          throw Error("extrude: step " + std::to_string(step) + " puts vertex " +
                      std::to_string(base[i]) + " at a non-finite position");
      layer[i] = model.add_vertex(p, chart_rule(model.chart[base[i]], p, t));
    }
    std::vector<int32_t> top_faces;
    for (size_t j = 0; j < faces.size(); ++j) {
      const ModelFace& source = model.faces[faces[j]];
      ModelCell cell;
      cell.kind = CellKind::kPrism;
      for (int k = 0; k < 3; ++k) {
        const size_t i = base_index.at(source.vertices[k]);
        cell.vertices[k] = previous_layer[i];
        cell.vertices[k + 3] = layer[i];
      }
      const auto cell_id = static_cast<int32_t>(model.cells.size());
      const auto& v = cell.vertices;
      const std::array<std::array<int32_t, 4>, 5> corners = {{
          {v[0], v[1], v[2], kNoIndex},
          {v[3], v[4], v[5], kNoIndex},
          {v[0], v[1], v[4], v[3]},
          {v[1], v[2], v[5], v[4]},
          {v[2], v[0], v[3], v[5]},
      }};
      for (int k = 0; k < 5; ++k) {
        ModelFace face;
        face.vertices = corners[k];
        face.cell = cell_id;
        cell.faces[k] = static_cast<int32_t>(model.faces.size());
        model.faces.push_back(face);
      }
      if (step == 1) result.bottom_faces.push_back(cell.faces[0]);
      top_faces.push_back(cell.faces[1]);
      result.cells.push_back(cell_id);
      model.cells.push_back(cell);
    }
    previous_layer = layer;
    result.top_faces = top_faces;
  }
  result.top_vertices = previous_layer;
  update_pairs(model);
  return result;
}

void set_boundary(ExtrusionModel& model, const std::vector<int32_t>& faces,
                  const std::string& name) {
  auto it = std::find(model.boundary_names.begin(), model.boundary_names.end(), name);
  const auto id = static_cast<int32_t>(it - model.boundary_names.begin());
  if (it == model.boundary_names.end()) model.boundary_names.push_back(name);
  for (int32_t f : faces) {
    if (f < 0 || static_cast<size_t>(f) >= model.faces.size())
      throw Error("set_boundary \"" + name + "\": no face " + std::to_string(f));
    model.faces[f].boundary = id;
  }
}

// ---------------------------------------------------------------------------------------------
// Welding and clean-up

int32_t weld_vertices(ExtrusionModel& model, const std::vector<int32_t>& vertices,
                      const Vec4& position, const Vec3& chart_point) {
  if (vertices.empty()) throw Error("weld: no vertices selected");
  std::vector<bool> selected(model.vertex_count(), false);
  for (int32_t v : vertices) {
    if (v < 0 || static_cast<size_t>(v) >= model.vertex_count())
      throw Error("weld: no vertex " + std::to_string(v));
    selected[v] = true;
  }
  const int32_t kept = vertices.front();
  model.positions[kept] = position;
  model.chart[kept] = chart_point;
  auto weld = [&](int32_t v) { return v != kNoIndex && selected[v] ? kept : v; };

  for (size_t c = 0; c < model.cells.size(); ++c) {
    ModelCell& cell = model.cells[c];
    int bottom = 0, top = 0;
    for (int k = 0; k < cell.vertex_count(); ++k)
      if (selected[cell.vertices[k]]) ++(k < 3 || cell.kind == CellKind::kTet ? bottom : top);
    if (bottom + top <= 1) {
      for (int32_t& v : cell.vertices) v = weld(v);
      continue;
    }
    if (cell.kind == CellKind::kPrism && (bottom == 3 || top == 3) && bottom + top == 3) {
      // The collapsed triangle becomes the apex over the other one.
      const int first = top == 3 ? 0 : 3;
      cell.vertices = {cell.vertices[first],
                       cell.vertices[first + 1],
                       cell.vertices[first + 2],
                       kept,
                       kNoIndex,
                       kNoIndex};
      cell.kind = CellKind::kTet;
      continue;
    }
    throw Error("weld: cell " + std::to_string(c) + " has " + std::to_string(bottom + top) +
                " welded vertices and would collapse into something other than a tet");
  }

  std::vector<bool> removed(model.faces.size(), false);
  for (size_t f = 0; f < model.faces.size(); ++f) {
    ModelFace& face = model.faces[f];
    std::array<int32_t, 4> corners{kNoIndex, kNoIndex, kNoIndex, kNoIndex};
    int n = 0;
    for (int k = 0; k < face.corner_count(); ++k) {
      const int32_t v = weld(face.vertices[k]);
      // Corners are listed round the face, so welded corners are neighbours: drop repeats.
      if (n == 0 || (corners[n - 1] != v && !(k == face.corner_count() - 1 && corners[0] == v)))
        corners[n++] = v;
    }
    if (n < 3) removed[f] = true;
    face.vertices = corners;
  }
  compact_faces(model, removed);
  update_pairs(model);
  return kept;
}

LoneGeometryRemoved remove_lone_faces(ExtrusionModel& model) {
  LoneGeometryRemoved removed_count;
  std::vector<bool> removed(model.faces.size(), false);
  for (size_t f = 0; f < model.faces.size(); ++f)
    if (model.faces[f].cell == kNoIndex) {
      removed[f] = true;
      ++removed_count.faces;
    }
  compact_faces(model, removed);
  update_pairs(model);

  std::vector<bool> used(model.vertex_count(), false);
  for (const ModelFace& f : model.faces)
    for (int k = 0; k < f.corner_count(); ++k) used[f.vertices[k]] = true;
  for (const ModelCell& c : model.cells)
    for (int k = 0; k < c.vertex_count(); ++k) used[c.vertices[k]] = true;
  std::vector<int32_t> new_id(model.vertex_count(), kNoIndex);
  std::vector<Vec4> positions;
  std::vector<Vec3> chart;
  for (size_t v = 0; v < model.vertex_count(); ++v) {
    if (!used[v]) {
      ++removed_count.vertices;
      continue;
    }
    new_id[v] = static_cast<int32_t>(positions.size());
    positions.push_back(model.positions[v]);
    chart.push_back(model.chart[v]);
  }
  if (removed_count.vertices == 0) return removed_count;
  model.positions = std::move(positions);
  model.chart = std::move(chart);
  for (ModelFace& f : model.faces)
    for (int k = 0; k < f.corner_count(); ++k) f.vertices[k] = new_id[f.vertices[k]];
  for (ModelCell& c : model.cells)
    for (int k = 0; k < c.vertex_count(); ++k) c.vertices[k] = new_id[c.vertices[k]];
  return removed_count;
}

// ---------------------------------------------------------------------------------------------
// Triangulation

namespace {

double signed_chart_volume(const std::vector<Vec3>& chart, const Tet& t) {
  const Vec3 &p = chart[t[0]], &a = chart[t[1]], &b = chart[t[2]], &c = chart[t[3]];
  const double u[3] = {a[0] - p[0], a[1] - p[1], a[2] - p[2]};
  const double v[3] = {b[0] - p[0], b[1] - p[1], b[2] - p[2]};
  const double w[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}

std::string chart_points_text(const ExtrusionModel& model, const ModelCell& cell) {
  std::ostringstream s;
  s.precision(6);
  for (int k = 0; k < cell.vertex_count(); ++k) {
    const Vec3& p = model.chart[cell.vertices[k]];
    s << (k ? " " : "") << cell.vertices[k] << ":(" << p[0] << "," << p[1] << "," << p[2] << ")";
  }
  return s.str();
}

}  // namespace

SpaceMesh triangulate(const ExtrusionModel& model, const TriangulateOptions& options) {
  // A space-mesh has only tets: lone faces and unused vertices would become dangling geometry.
  const size_t lone = lone_faces(model).size();
  if (lone > 0)
    throw Error("triangulate: " + std::to_string(lone) +
                " lone faces remain; call remove_lone_faces first");
  std::vector<bool> used(model.vertex_count(), false);
  for (const ModelCell& c : model.cells)
    for (int k = 0; k < c.vertex_count(); ++k) used[c.vertices[k]] = true;
  const auto unused = std::find(used.begin(), used.end(), false);
  if (unused != used.end())
    throw Error("triangulate: vertex " + std::to_string(unused - used.begin()) +
                " belongs to no cell; call remove_lone_faces first");
  SpaceMesh mesh;
  mesh.chart = model.chart;
  mesh.embedding = model.positions;
  mesh.tets.reserve(model.cells.size() * 3);
  for (size_t c = 0; c < model.cells.size(); ++c) {
    const ModelCell& cell = model.cells[c];
    std::vector<Tet> tets;
    int32_t prism_id = kNoIndex;
    if (cell.kind == CellKind::kPrism) {
      PrismVertices prism;
      std::copy(cell.vertices.begin(), cell.vertices.end(), prism.begin());
      const size_t p = mesh.prisms.prism_vertices.size();
      const int configuration = options.choose_configuration
                                    ? options.choose_configuration(p, prism)
                                    : dompierre_configuration(prism);
      for (const auto& local : prism_split_local(configuration))
        tets.push_back({prism[local[0]], prism[local[1]], prism[local[2]], prism[local[3]]});
      prism_id = static_cast<int32_t>(p);
      mesh.prisms.prism_vertices.push_back(prism);
    } else {
      tets.push_back({cell.vertices[0], cell.vertices[1], cell.vertices[2], cell.vertices[3]});
    }
    // The table's tets share one orientation; whether it is positive depends on which side of
    // the bottom triangle the chart puts the top, so flip them together.
    const bool mirrored = signed_chart_volume(mesh.chart, tets.front()) < 0;
    for (Tet& t : tets) {
      if (mirrored) std::swap(t[2], t[3]);
      if (!(signed_chart_volume(mesh.chart, t) > 0))
        throw Error("triangulate: cell " + std::to_string(c) +
                    " does not split into positive tets in the chart (degenerate or twisted "
                    "prism); chart points " +
                    chart_points_text(model, cell));
      mesh.tets.push_back(t);
      mesh.prisms.tet_prism.push_back(prism_id);
    }
  }
  if (mesh.prisms.prism_vertices.empty()) mesh.prisms = PrismRecord{};
  compute_neighbors(mesh);

  mesh.boundary_names = model.boundary_names;
  const auto unnamed = static_cast<int32_t>(mesh.boundary_names.size());
  for (const ModelFace& f : model.faces)
    if (f.cell != kNoIndex && f.pair == kNoIndex && !f.is_quad() && f.boundary != kNoIndex) {
      BoundaryFace tagged;
      tagged.vertices = {f.vertices[0], f.vertices[1], f.vertices[2]};
      tagged.boundary_id = f.boundary;
      mesh.boundary_faces.push_back(tagged);
    }
  rebuild_boundary_faces(mesh, unnamed);
  if (std::any_of(mesh.boundary_faces.begin(), mesh.boundary_faces.end(),
                  [&](const BoundaryFace& b) { return b.boundary_id == unnamed; }))
    mesh.boundary_names.push_back("unnamed");
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// 2D: curves into strips

Strip extrude_polyline(const Polyline& curve, const ExtrudeOptions& options) {
  if (options.steps < 1)
    throw Error("extrusion steps must be >= 1, got " + std::to_string(options.steps));
  Strip strip;
  strip.points = curve.points;
  const auto n = static_cast<int32_t>(curve.points.size());
  std::vector<int32_t> previous(n);
  for (int32_t i = 0; i < n; ++i) previous[i] = i;
  for (int step = 1; step <= options.steps; ++step) {
    const double t = static_cast<double>(step) / options.steps;
    std::vector<int32_t> layer(n);
    for (int32_t i = 0; i < n; ++i) {
      layer[i] = static_cast<int32_t>(strip.points.size());
      strip.points.push_back(extruded_position(curve.points[i], options, t));
    }
    for (const auto& e : curve.edges) {
      const int32_t a = previous[e[0]], b = previous[e[1]], a2 = layer[e[0]], b2 = layer[e[1]];
      // Corners in order a, b, b', a'; the diagonal runs through the smallest id.
      if (std::min(a, b2) < std::min(b, a2)) {
        strip.triangles.push_back({a, b, b2});
        strip.triangles.push_back({a, b2, a2});
      } else {
        strip.triangles.push_back({a, b, a2});
        strip.triangles.push_back({b, b2, a2});
      }
    }
    previous = layer;
  }
  return strip;
}

}  // namespace spacemesh
