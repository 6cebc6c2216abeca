#include "scene_support.h"

#include <cstdio>

#include "spacemesh/app/options.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/io/scene_file.h"
#include "spacemesh/io/surface_io.h"
#include "spacemesh/meshing/spaces.h"
#include "spacemesh/util/error.h"
#include "trace_support.h"

namespace spacemesh::app {

Scene load_scene(const std::string& path) {
  return read_scene_file(path);
}

namespace {

std::string vec3_text(const Vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v[0], v[1], v[2]);
  return text;
}

}  // namespace

void apply_scene(const Scene& scene, RenderCommand& command) {
  auto unset = [&](const char* flag) { return command.given.count(flag) == 0; };
  if (scene.eye && unset("--eye")) command.eye = vec3_text(*scene.eye);
  if (scene.look && unset("--look")) command.look = vec3_text(*scene.look);
  if (scene.up && unset("--up")) command.up = vec3_text(*scene.up);
  if (scene.fov_degrees && unset("--fov")) {
    // The file's fov is checked against the camera here, so a bad one is named by the file and
    // its key (exit 1), not as the --fov it never was; a bad --camera stays a usage error.
    parse_camera(command.camera, std::nullopt);
    try {
      parse_camera(command.camera, *scene.fov_degrees);
    } catch (const Error& e) {
      std::string why = e.what();
      const std::string flag = "--fov ";
      if (why.rfind(flag, 0) == 0) why = why.substr(flag.size());
      throw Error(scene.source + ": camera: key 'fov': " + why, ErrorKind::kInvalidInput);
    }
    command.fov_degrees = *scene.fov_degrees;
  }
  if (scene.width && scene.height && unset("--size"))
    command.size = std::to_string(*scene.width) + "x" + std::to_string(*scene.height);
  if (scene.shade && unset("--shade")) {
    // A bad shade in the file is bad input (exit 1) named by file and key, not a usage error.
    try {
      parse_shade(*scene.shade, scene.source + ": sky: key 'shade':");
    } catch (const Error& e) {
      throw Error(e.what(), ErrorKind::kInvalidInput);
    }
    command.shade = *scene.shade;
  }
}

SpaceSource scene_space(const std::string& mesh_path, const Scene* scene, const char* command) {
  SpaceSource space;
  if (!mesh_path.empty()) {
    space.mesh = mesh_path;
  } else if (scene) {
    space.mesh = scene->space_mesh;
    space.spec = scene->space_spec;
  }
  if (space.empty())
    throw Error(
        std::string(command) + " needs MESH, or --scene FILE whose [space] names a mesh or a spec",
        ErrorKind::kUsage);
  return space;
}

PackedMesh load_space(const SpaceSource& space, bool check, std::ostream& log) {
  if (!space.mesh.empty()) return load_checked_mesh(space.mesh, check, log);
  const SpaceSpec spec = parse_spec_file(space.spec);
  log << "spacetrace: generating the scene's space from " << space.spec << "\n" << std::flush;
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = check;
  const GenerateResult result = generate_space(spec, options, read_surface);
  if (check && !result.checks.passed())
    throw Error(space.spec + ": the generated mesh fails its checks (--no-check traces it anyway)");
  return pack_bases(result.mesh);
}

void report_objects(const PackedMesh& mesh, const ObjectIndex& index, std::ostream& log,
                    const char* program) {
  // An object no tet reaches lies outside the space: it can never be seen, which is worth a word.
  std::vector<bool> reached(index.objects.size(), false);
  for (int32_t id : index.tet_objects) reached[static_cast<size_t>(id)] = true;
  for (size_t k = 0; k < reached.size(); ++k)
    if (!reached[k])
      log << program << ": warning: object '" << index.objects[k].name
          << "' lies outside the space (no tet reaches it)\n";
  // An object across a boundary is cut off there (rays end at the boundary): a likely mistake.
  const std::vector<int32_t> crossed = objects_on_boundaries(mesh, index);
  for (size_t k = 0; k < crossed.size(); ++k)
    if (crossed[k] >= 0) {
      const size_t b = static_cast<size_t>(crossed[k]);
      log << program << ": warning: object '" << index.objects[k].name << "' overlaps the boundary "
          << (b < mesh.boundary_names.size() && !mesh.boundary_names[b].empty()
                  ? "'" + mesh.boundary_names[b] + "'"
                  : std::to_string(b))
          << " of the space; rays end at the boundary, so the object is cut off there\n";
    }
  // A local object is exact only in the flat geometry of the tet that holds its centre.
  for (size_t k = 0; k < index.placements.size(); ++k)
    if (index.placements[k].overflows)
      log << program << ": warning: object '" << index.objects[k].name
          << "' (frame = \"local\") overflows tet " << index.placements[k].tet
          << ", which holds its centre; it is sized in that tet's flat metric, and beyond the tet "
             "it is drawn as the same chart region (its affine continuation), not in the metric "
             "there\n";
  log << program << ": " << index.objects.size() << " objects, " << index.tet_objects.size()
      << " tet entries\n";
}

std::shared_ptr<const ObjectIndex> attach_objects(const PackedMesh& mesh,
                                                  const std::vector<SceneObject>& objects,
                                                  Walker& walker, std::ostream& log) {
  if (objects.empty()) return nullptr;
  auto index = std::make_shared<const ObjectIndex>(index_objects(mesh, objects));
  report_objects(mesh, *index, log);
  walker.set_objects(index);
  return index;
}

void add_object_hit_json(const PackedMesh& mesh, const ObjectIndex& index, const RayHit& hit,
                         nlohmann::ordered_json& hit_json) {
  const ObjectHit h = object_hit(mesh, index, hit);
  hit_json["object"] = index.objects[static_cast<size_t>(h.object)].name;
  hit_json["normal"] = {h.normal[0], h.normal[1], h.normal[2]};
  hit_json["normal_embedding"] = {h.normal_embedding[0], h.normal_embedding[1],
                                  h.normal_embedding[2], h.normal_embedding[3]};
  hit_json["cosine"] = h.cosine;
}

}  // namespace spacemesh::app
