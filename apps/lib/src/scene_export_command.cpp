#include "scene_export_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <limits>

#include "scene_support.h"
#include "spacemesh/io/objects_vtp.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/scene.h"
#include "spacemesh/util/error.h"

namespace spacemesh::app {

CLI::App* add_scene_export_subcommand(CLI::App& app, SceneExportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "scene-export",
      "Write a scene's objects as triangulated surfaces (.vtp, chart coordinates, R^4 embedding "
      "as point data, object id and colour as cell data) to open beside the mesh in ParaView");
  sub->add_option("SCENE", command.scene, "scene file (TOML, docs/scenes.md)")->required();
  sub->add_option("--mesh", command.mesh,
                  "space-mesh .vtu or .bases (default: the scene's [space]); it gives the "
                  "embedding of each point");
  sub->add_option("-o,--output", command.output, "output .vtp")->required();
  sub->add_flag("--no-check", command.no_check,
                "use a mesh that spacemesh's checks reject (by default it is refused)");
  return sub;
}

void run_scene_export(const SceneExportCommand& command, std::ostream& log) {
  if (std::filesystem::path(command.output).extension() != ".vtp")
    throw Error("-o " + command.output + ": scene-export writes VTK PolyData; name the file .vtp",
                ErrorKind::kUsage);
  const Scene scene = load_scene(command.scene);
  if (scene.objects.empty()) throw Error(command.scene + ": the scene has no [[objects]]");
  const SpaceSource space = scene_space(command.mesh, &scene, "scene-export");
  const PackedMesh mesh = load_space(space, !command.no_check, log);
  const PointLocator locator(mesh);
  ObjectSurfaces out;
  for (size_t k = 0; k < scene.objects.size(); ++k) {
    // A frame = "local" object is exported where the tracer draws it: placed through its tet.
    const SceneObject o = place_local_object(mesh, locator, scene.objects[k], nullptr);
    const ObjectSurface s = object_surface(o);
    const int32_t first = static_cast<int32_t>(out.chart.size());
    for (const Vec3& p : s.vertices) {
      out.chart.push_back(p);
      // The embedding of the point through the tet that holds it; NaN where the chart point is
      // not in the space (an object may reach past a boundary).
      Vec4 e;
      e.fill(std::numeric_limits<double>::quiet_NaN());
      if (const auto at = locator.locate(p)) {
        e = {0, 0, 0, 0};
        const Tet& tet = mesh.tets[static_cast<size_t>(at->tet)];
        for (int v = 0; v < 4; ++v)
          for (int c = 0; c < 4; ++c) e[c] += at->weights[v] * mesh.embedding[tet[v]][c];
      }
      out.embedding.push_back(e);
    }
    for (const auto& f : s.faces) {
      out.triangles.push_back({first + f[0], first + f[1], first + f[2]});
      out.object.push_back(static_cast<int32_t>(k));
    }
    out.names.push_back(o.name);
    out.color.push_back(o.color);
  }
  size_t outside = 0;
  for (const Vec4& e : out.embedding) outside += std::isnan(e[0]);
  write_objects_vtp(out, command.output);
  log << "spacetrace: wrote " << command.output << ": " << scene.objects.size() << " objects, "
      << out.triangles.size() << " triangles, " << out.chart.size() << " points";
  if (outside > 0) log << " (" << outside << " outside the space, embedding NaN)";
  log << "\n";
}

}  // namespace spacemesh::app
