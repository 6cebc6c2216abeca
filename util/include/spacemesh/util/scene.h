// A scene: the space, the camera, the sky and the objects in it, as plain structs that one layer
// makes and another uses (io reads scene files into them, the tracer walks rays among the
// objects, the app applies the camera). All positions are chart coordinates (docs/scenes.md).
//
// An object given in chart coordinates is the region of the space that those chart points fill:
// it is deformed by the space exactly as the space is (curved space has no rigid bodies).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spacemesh/util/image.h"
#include "spacemesh/util/vec.h"

namespace spacemesh {

// kEllipsoid is not a shape a scene file names: a sphere of frame = "local" becomes one when it is
// placed in the chart (the tracer's index_objects).
enum class ObjectShape { kSphere, kBox, kCylinder, kDisc, kMesh, kEllipsoid };
inline const char* object_shape_name(ObjectShape shape) {
  switch (shape) {
    case ObjectShape::kSphere:
      return "sphere";
    case ObjectShape::kBox:
      return "box";
    case ObjectShape::kCylinder:
      return "cylinder";
    case ObjectShape::kDisc:
      return "disc";
    case ObjectShape::kMesh:
      return "mesh";
    case ObjectShape::kEllipsoid:
      return "ellipsoid";
  }
  return "sphere";
}

// How an object's sizes are read (docs/scenes.md). kChart: every length is a chart length, and
// the object is the region those chart points fill. kLocal (a single-cell object, dissertation
// 4.6.2): `center` is a chart point, but radius, half sizes and a mesh's offsets from its centre
// are metric lengths along an orthonormal frame of the flat tet that holds the centre;
// index_objects places such an object in the chart through that tet's affine map.
enum class ObjectFrame { kChart, kLocal };

// One object, all in chart coordinates. Only the fields of its shape are read.
struct SceneObject {
  std::string name;
  // Where the object was given, for messages ("scene.toml: objects[2] 'ball'"); may be empty.
  std::string origin;
  ObjectShape shape = ObjectShape::kSphere;
  ObjectFrame frame = ObjectFrame::kChart;
  Vec3 color{0.8, 0.8, 0.8};  // linear RGB in [0, 1]
  // How the surface is coloured (docs/scenes.md, "Colours, checkers and textures"): the plain
  // colour, a solid checker of `color` and `checker_color2` in cubes of edge `checker_size` in
  // the object's frame (object_frame in tracer/scene.h), or `texture` mapped by the shape's
  // own parametrisation (texture_file is its path, for messages).
  enum class Pattern { kPlain, kChecker, kTexture };
  Pattern pattern = Pattern::kPlain;
  double checker_size = 0;
  Vec3 checker_color2{0.2, 0.2, 0.2};
  std::string texture_file;
  std::shared_ptr<const RgbImage> texture;
  // sphere: center, radius. box: center, half_size, axes (the box's own x, y, z axes in the
  // chart, orthonormal). cylinder: from, to (the centres of its two flat ends), radius.
  // disc: center, normal (unit), radius.
  // ellipsoid: center, axes (its three semi-axes as chart vectors, any lengths, independent).
  // A box whose frame is kLocal has, once placed, `axes` that are the chart images of the
  // tet's orthonormal frame: of unit metric length, not of unit chart length, nor orthogonal in
  // the chart (the box is a chart parallelepiped).
  // A cylinder of frame kLocal is read with `center` (chart) and from, to the metric offsets of
  // its end centres in the tet's frame (-L/2 and +L/2 along its axis); a local disc's normal is
  // in the tet's frame. Once placed, from and to are chart points, `axes` are the chart images
  // of a metric-orthonormal frame whose third axis is the cylinder's axis (the disc's normal,
  // then `normal` is the chart normal of its plane), and the radius stays metric: an elliptic
  // cylinder or disc in the chart.
  Vec3 center{};
  double radius = 0;
  Vec3 half_size{};
  std::array<Vec3, 3> axes{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 from{}, to{};
  Vec3 normal{0, 0, 1};
  // mesh: the triangles of a surface file, already placed in the chart (scaled, rotated and
  // moved as the scene says), so every layer after the reader sees chart coordinates only.
  std::string file;  // the surface file, for messages
  std::vector<Vec3> mesh_vertices;
  std::vector<std::array<int32_t, 3>> mesh_faces;
};

// A scene file's contents (io/scene_file.h reads it). Paths are resolved against the scene
// file's folder. Unset optionals are left to the command line or its defaults.
struct Scene {
  std::string source;      // the file it was read from, for messages
  std::string space_mesh;  // [space] mesh: a .vtu or .bases file
  std::string space_spec;  // [space] spec: a space spec (.toml) to generate the mesh from
  std::optional<Vec3> eye, look, up;
  std::optional<double> fov_degrees;
  std::optional<int> width, height;
  std::optional<std::string> shade;  // [sky] shade, as --shade takes it (texture path resolved)
  std::vector<SceneObject> objects;
};

}  // namespace spacemesh
