// Scene files (toml++): strict parsing that names the file, the object and the key of every
// problem, as the space spec reader does.
#include "spacemesh/io/scene_file.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "spacemesh/io/image_io.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/strict_toml_reader.h"

namespace spacemesh {

namespace {

// Each table is read by its own reader, whose `where` ("camera", "objects[2] 'ball'") prefixes
// every message after the file.
using Reader = StrictTomlReader;

std::string resolve(const std::string& path, const std::filesystem::path& base_dir) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (base_dir / p).lexically_normal().string();
}

// The box's axes after rotating the chart axes by rx about x, then ry about y, then rz about z
// (degrees): R = Rz Ry Rx, and axis a is column a of R.
std::array<Vec3, 3> rotated_axes(const Vec3& degrees) {
  const double rx = degrees[0] * M_PI / 180, ry = degrees[1] * M_PI / 180,
               rz = degrees[2] * M_PI / 180;
  const double cx = std::cos(rx), sx = std::sin(rx), cy = std::cos(ry), sy = std::sin(ry),
               cz = std::cos(rz), sz = std::sin(rz);
  const double r[3][3] = {{cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx},
                          {sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx},
                          {-sy, cy * sx, cy * cx}};
  std::array<Vec3, 3> axes{};
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) axes[a][c] = r[c][a];
  return axes;
}

// A mesh object's surface, read with OpenMesh (surface_io) and placed in the chart: each vertex
// scaled (per axis), then rotated as a box is, then moved to `center`. A file that cannot be
// read, is non-manifold or has no faces is refused with the surface reader's message, which names
// the file.
void read_mesh_object(const toml::table& t, const Reader& in, const std::filesystem::path& base_dir,
                      SceneObject& o) {
  o.file =
      resolve(in.string(in.need(t, "file", "an OBJ, OFF, PLY or STL surface"), "file"), base_dir);
  if (const toml::node* c = t.get("center")) o.center = in.vec3(*c, "center");
  Vec3 factor{1, 1, 1};
  if (const toml::node* f = t.get("scale")) {
    if (f->is_array()) {
      factor = in.vec3(*f, "scale");
      for (int c = 0; c < 3; ++c)
        if (!(factor[c] > 0))
          in.fail("scale", "every factor must be > 0, got scale[" + std::to_string(c) +
                               "] = " + format_number(factor[c]));
    } else {
      const double k = in.positive(*f, "scale");
      factor = {k, k, k};
    }
  }
  const std::array<Vec3, 3> axes = t.get("rotation")
                                       ? rotated_axes(in.vec3(*t.get("rotation"), "rotation"))
                                       : std::array<Vec3, 3>{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  TriangleSurface surface;
  try {
    surface = read_surface(o.file);
  } catch (const Error& e) {
    in.fail("file", e.what());
  }
  o.axes = axes;  // the mesh's own frame, which checkers and textures are laid out in
  o.mesh_vertices.reserve(surface.vertices.size());
  for (const Vec3& v : surface.vertices) {
    Vec3 x = o.center;
    for (int a = 0; a < 3; ++a) x = add(x, scale(axes[a], factor[a] * v[a]));
    o.mesh_vertices.push_back(x);
  }
  o.mesh_faces.reserve(surface.faces.size());
  for (const Tri& f : surface.faces) {
    const Vec3 e1 = sub(o.mesh_vertices[f[0]], o.mesh_vertices[f[1]]);
    const Vec3 e2 = sub(o.mesh_vertices[f[0]], o.mesh_vertices[f[2]]);
    const Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]};
    // A triangle of no area has no normal to shade with and is never hit; drop it.
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
    o.mesh_faces.push_back({f[0], f[1], f[2]});
  }
  if (o.mesh_faces.empty())
    in.fail("file", o.file + ": the surface has no triangle of non-zero area");
}

Vec3 unit_colour(const toml::node& n, const Reader& in, const std::string& key) {
  const Vec3 colour = in.vec3(n, key);
  for (int k = 0; k < 3; ++k)
    if (colour[k] < 0 || colour[k] > 1)
      in.fail(key, "every channel must be in [0, 1], got " + format_number(colour[k]));
  return colour;
}

// The keys that colour an object's surface beyond its plain `color`, on every shape (one place,
// so that the shape keys above stay as they are): checker = { size = S, color2 = [r, g, b] }, or
// texture = "FILE" (PNG or JPEG, relative to the scene file), not both.
const std::set<std::string> kPatternKeys = {"checker", "texture"};

void read_object_pattern(const toml::table& t, const Reader& in,
                         const std::filesystem::path& base_dir, SceneObject& o) {
  const toml::node* checker = t.get("checker");
  const toml::node* texture = t.get("texture");
  if (checker && texture) in.fail("texture", "an object takes either checker or texture, not both");
  if (checker) {
    const toml::table* c = checker->as_table();
    if (!c)
      in.fail("checker",
              "must be a table { size = S, color2 = [r, g, b] }, got " + toml_type_name(*checker));
    for (const auto& [k, v] : *c) {
      const std::string key(k.str());
      if (key != "size" && key != "color2")
        in.fail("checker." + key, "unknown key (allowed in checker: color2, size)");
    }
    const toml::node* size = c->get("size");
    if (!size) in.fail("checker.size", "missing (the edge of the checker's cubes, in the chart)");
    o.checker_size = in.positive(*size, "checker.size");
    if (const toml::node* c2 = c->get("color2"))
      o.checker_color2 = unit_colour(*c2, in, "checker.color2");
    o.pattern = SceneObject::Pattern::kChecker;
  }
  if (texture) {
    const std::string file = in.string(*texture, "texture");
    if (file.empty()) in.fail("texture", "must name an image file (PNG or JPEG)");
    o.texture_file = resolve(file, base_dir);
    try {
      o.texture = std::make_shared<const RgbImage>(read_image(o.texture_file));
    } catch (const Error& e) {
      in.fail("texture", e.what());
    }
    o.pattern = SceneObject::Pattern::kTexture;
  }
}

// The object's `frame`: "chart" (the default: its lengths are chart lengths) or "local" (its
// lengths are metric, in the tangent frame of the tet that holds its centre; the tracer places it).
// Every shape takes "local" (a cylinder and a disc become elliptic ones in the chart, which the
// kernel draws exactly); a local cylinder's own keys are read with its shape.
ObjectFrame read_frame(const toml::table& t, const Reader& in, const std::string& shape) {
  const toml::node* f = t.get("frame");
  if (!f) return ObjectFrame::kChart;
  const std::string frame = in.string(*f, "frame");
  if (frame == "chart") return ObjectFrame::kChart;
  if (frame != "local") in.fail("frame", "unknown frame '" + frame + "' (known: chart, local)");
  // Corners are chart points; a local box's extent is metric, so it is given by its size.
  if (shape == "box" && (t.get("min") || t.get("max")))
    in.fail(t.get("min") ? "min" : "max",
            "a box of frame = \"local\" takes center and size (metric edge lengths), not min "
            "and max");
  return ObjectFrame::kLocal;
}

SceneObject read_object(const toml::table& t, const Reader& in,
                        const std::filesystem::path& base_dir) {
  SceneObject o;
  o.name = in.string(in.need(t, "name", "every object has a name"), "name");
  const std::string shape =
      in.string(in.need(t, "shape", "sphere, box, cylinder, pole, disc or mesh"), "shape");
  std::set<std::string> keys = {"name", "shape", "color", "frame"};
  keys.insert(kPatternKeys.begin(), kPatternKeys.end());
  if (shape == "sphere") {
    o.shape = ObjectShape::kSphere;
    keys.insert({"center", "radius"});
    in.only_keys(t, keys, "", " for a sphere");
    o.center = in.vec3(in.need(t, "center", "the sphere's centre, chart coordinates"), "center");
    o.radius = in.positive(in.need(t, "radius", "the sphere's radius: chart, or metric when local"),
                           "radius");
  } else if (shape == "box") {
    o.shape = ObjectShape::kBox;
    keys.insert({"min", "max", "center", "size", "rotation"});
    in.only_keys(t, keys, "", " for a box");
    const bool corners = t.get("min") || t.get("max");
    const bool centred = t.get("center") || t.get("size");
    if (corners && centred)
      in.fail(t.get("min") ? "min" : "max",
              "a box takes either min and max or center and size, not both");
    if (corners) {
      const Vec3 lo = in.vec3(in.need(t, "min", "the box's lowest corner"), "min");
      const Vec3 hi = in.vec3(in.need(t, "max", "the box's highest corner"), "max");
      for (int c = 0; c < 3; ++c)
        if (!(hi[c] > lo[c]))
          in.fail("max", "must exceed min in every coordinate (a degenerate box), got max[" +
                             std::to_string(c) + "] = " + format_number(hi[c]) + " <= min[" +
                             std::to_string(c) + "] = " + format_number(lo[c]));
      for (int c = 0; c < 3; ++c) {
        o.center[c] = 0.5 * (lo[c] + hi[c]);
        o.half_size[c] = 0.5 * (hi[c] - lo[c]);
      }
    } else {
      o.center =
          in.vec3(in.need(t, "center", "a box takes min and max, or center and size"), "center");
      const Vec3 size =
          in.vec3(in.need(t, "size", "the box's edge lengths along its axes"), "size");
      for (int c = 0; c < 3; ++c) {
        if (!(size[c] > 0))
          in.fail("size", "every edge length must be > 0 (a degenerate box), got size[" +
                              std::to_string(c) + "] = " + format_number(size[c]));
        o.half_size[c] = 0.5 * size[c];
      }
    }
    if (const toml::node* r = t.get("rotation")) o.axes = rotated_axes(in.vec3(*r, "rotation"));
  } else if (shape == "cylinder" || shape == "pole") {
    o.shape = ObjectShape::kCylinder;
    const toml::node* f = t.get("frame");
    if (f && f->value<std::string>() == std::string("local")) {
      // Its ends are not chart points: it is placed by its centre, with a metric length along
      // an axis of the tet's frame (scene.h: from and to are then metric offsets from center).
      if (t.get("from") || t.get("to"))
        in.fail(t.get("from") ? "from" : "to",
                "a " + shape +
                    " of frame = \"local\" takes center, axis and length (metric), not from "
                    "and to");
      keys.insert({"center", "axis", "length", "radius"});
      in.only_keys(t, keys, "", " for a local " + shape);
      o.center =
          in.vec3(in.need(t, "center", "the " + shape + "'s centre, chart coordinates"), "center");
      const Vec3 axis = normalized(in.nonzero(
          in.need(t, "axis", "the " + shape + "'s axis, in the tet's metric frame"), "axis"));
      const double length = in.positive(
          in.need(t, "length", "the " + shape + "'s metric length along its axis"), "length");
      o.from = scale(axis, -0.5 * length);
      o.to = scale(axis, 0.5 * length);
      o.radius = in.positive(in.need(t, "radius", "the " + shape + "'s metric radius"), "radius");
    } else {
      keys.insert({"from", "to", "radius"});
      in.only_keys(t, keys, "", " for a " + shape);
      o.from = in.vec3(in.need(t, "from", "the centre of one end, chart coordinates"), "from");
      o.to = in.vec3(in.need(t, "to", "the centre of the other end"), "to");
      if (o.from == o.to) in.fail("to", "must differ from 'from' (a cylinder of length 0)");
      o.radius = in.positive(
          in.need(t, "radius", "the cylinder's radius: chart, or metric when local"), "radius");
    }
  } else if (shape == "disc") {
    o.shape = ObjectShape::kDisc;
    keys.insert({"center", "normal", "radius"});
    in.only_keys(t, keys, "", " for a disc");
    o.center = in.vec3(in.need(t, "center", "the disc's centre, chart coordinates"), "center");
    o.normal = normalized(in.nonzero(
        in.need(t, "normal", "the disc's normal: chart, or in the tet's metric frame when local"),
        "normal"));
    o.radius = in.positive(in.need(t, "radius", "the disc's radius: chart, or metric when local"),
                           "radius");
  } else if (shape == "mesh") {
    o.shape = ObjectShape::kMesh;
    keys.insert({"file", "center", "scale", "rotation"});
    in.only_keys(t, keys, "", " for a mesh");
    read_mesh_object(t, in, base_dir, o);
  } else {
    in.fail("shape",
            "unknown shape '" + shape + "' (known: sphere, box, cylinder, pole, disc, mesh)");
  }
  o.frame = read_frame(t, in, shape);
  if (const toml::node* c = t.get("color")) o.color = unit_colour(*c, in, "color");
  read_object_pattern(t, in, base_dir, o);
  return o;
}

Scene scene_from_table(const toml::table& root, const std::string& source,
                       const std::filesystem::path& base_dir) {
  const Reader top(source);
  top.only_keys(root, {"space", "camera", "sky", "objects"});
  Scene scene;
  scene.source = source;
  if (const toml::node* n = root.get("space")) {
    const toml::table* t = n->as_table();
    if (!t) top.fail("space", "must be a table [space]");
    const Reader in(source, {"space"});
    in.only_keys(*t, {"mesh", "spec"});
    if (t->get("mesh") && t->get("spec"))
      in.fail("spec", "a space is either a mesh file or a spec, not both");
    if (const toml::node* m = t->get("mesh"))
      scene.space_mesh = resolve(in.string(*m, "mesh"), base_dir);
    if (const toml::node* s = t->get("spec"))
      scene.space_spec = resolve(in.string(*s, "spec"), base_dir);
  }
  if (const toml::node* n = root.get("camera")) {
    const toml::table* t = n->as_table();
    if (!t) top.fail("camera", "must be a table [camera]");
    const Reader in(source, {"camera"});
    in.only_keys(*t, {"eye", "look", "up", "fov", "size"});
    if (const toml::node* v = t->get("eye")) scene.eye = in.vec3(*v, "eye");
    if (const toml::node* v = t->get("look")) scene.look = in.nonzero(*v, "look");
    if (const toml::node* v = t->get("up")) scene.up = in.nonzero(*v, "up");
    if (const toml::node* v = t->get("fov")) scene.fov_degrees = in.positive(*v, "fov");
    if (const toml::node* v = t->get("size")) {
      const toml::array* a = v->as_array();
      if (!a || a->size() != 2) in.fail("size", "must be [width, height] in pixels");
      int wh[2];
      for (size_t i = 0; i < 2; ++i) {
        const auto x = a->get(i)->value_exact<int64_t>();
        if (!x || *x < 1 || *x > 65536)
          in.fail("size", "width and height must be whole numbers of pixels, 1..65536");
        wh[i] = static_cast<int>(*x);
      }
      scene.width = wh[0];
      scene.height = wh[1];
    }
  }
  if (const toml::node* n = root.get("sky")) {
    const toml::table* t = n->as_table();
    if (!t) top.fail("sky", "must be a table [sky]");
    const Reader in(source, {"sky"});
    in.only_keys(*t, {"shade"});
    if (const toml::node* s = t->get("shade")) {
      std::string shade = in.string(*s, "shade");
      // A texture path is relative to the scene file, as every other path in it.
      const std::string prefix = "texture:";
      if (shade.rfind(prefix, 0) == 0 && shade.size() > prefix.size())
        shade = prefix + resolve(shade.substr(prefix.size()), base_dir);
      scene.shade = shade;
    }
  }
  if (const toml::node* n = root.get("objects")) {
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      top.fail("objects", "must be an array of tables, one [[objects]] per object");
    std::set<std::string> names;
    for (size_t i = 0; i < a->size(); ++i) {
      const toml::table& t = *a->get(i)->as_table();
      std::string where = "objects[" + std::to_string(i) + "]";
      if (const toml::node* name = t.get("name"))
        if (auto s = name->value_exact<std::string>()) where += " '" + *s + "'";
      const Reader in(source, {where});
      SceneObject o = read_object(t, in, base_dir);
      o.origin = source + ": " + where;
      if (o.name.empty()) in.fail("name", "must not be empty");
      if (!names.insert(o.name).second)
        in.fail("name", "another object is already called '" + o.name + "'");
      scene.objects.push_back(std::move(o));
    }
  }
  return scene;
}

}  // namespace

Scene parse_scene_text(const std::string& text, const std::string& source,
                       const std::string& base_dir) {
  return scene_from_table(parse_toml_text(text, source), source, base_dir);
}

Scene read_scene_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such scene file");
  return scene_from_table(parse_toml_file(path), path, std::filesystem::path(path).parent_path());
}

}  // namespace spacemesh
