// What render and ray do with a scene file (--scene): the file read before the mesh, the space
// it names (a mesh file, or a spec generated on the spot), its objects binned and handed to the
// walker, and the JSON of an object hit. Private to the app library.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "spacemesh/meshing/packed_bases.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/tracer/walker.h"

namespace spacemesh::app {

// The scene file read and validated (errors name the file, object and key: exit 1).
Scene load_scene(const std::string& path);

struct RenderCommand;
// Fills the render command's camera, size, shade and mesh from the scene wherever the command
// line did not give them (command.given).
void apply_scene(const Scene& scene, RenderCommand& command);

// The mesh to trace: `mesh_path` when given (the command line's MESH, which overrides the
// scene's space), else the scene's [space] mesh, else its [space] spec generated now. `command`
// names the subcommand in the message when there is none of them.
struct SpaceSource {
  std::string mesh;  // a .vtu or .bases path
  std::string spec;  // or a spec file to generate from
  bool empty() const { return mesh.empty() && spec.empty(); }
  const std::string& name() const { return mesh.empty() ? spec : mesh; }
};
SpaceSource scene_space(const std::string& mesh_path, const Scene* scene, const char* command);
PackedMesh load_space(const SpaceSource& space, bool check, std::ostream& log);

// Warns on `log` of each object that lies outside the space or overlaps one of its boundaries,
// and says how many objects and tet entries there are (lines begin with `program`).
void report_objects(const PackedMesh& mesh, const ObjectIndex& index, std::ostream& log,
                    const char* program = "spacetrace");

// Bins the objects into the mesh's tets and sets them on the walker; null (and nothing set)
// when there are none. Says on `log` how many objects and tet entries there are.
std::shared_ptr<const ObjectIndex> attach_objects(const PackedMesh& mesh,
                                                  const std::vector<SceneObject>& objects,
                                                  Walker& walker, std::ostream& log);

// The ray JSON's "hit" entries for an object hit: object (its name) and normal (chart, unit, on
// the side the ray came from), plus normal_embedding and cosine (docs/scenes.md).
void add_object_hit_json(const PackedMesh& mesh, const ObjectIndex& index, const RayHit& hit,
                         nlohmann::ordered_json& hit_json);

}  // namespace spacemesh::app
