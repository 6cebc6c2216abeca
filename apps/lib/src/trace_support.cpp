#include "trace_support.h"

#include <unistd.h>

#include <iostream>

#include "spacemesh/app/trace_commands.h"
#include "spacemesh/io/bases_file.h"

namespace spacemesh::app {

ModelRequest parse_models(const std::string& geodesics, const std::string& launch) {
  ModelRequest r;
  if (!geodesics.empty())
    r.geodesics = parse_flag("geodesics", "--geodesics",
                             [&] { return parse_geodesic_model(geodesics, "geodesics"); });
  if (!launch.empty())
    r.launch =
        parse_flag("launch", "--launch", [&] { return parse_launch_model(launch, "launch"); });
  return r;
}

Models choose_models(const PackedMesh& mesh, const std::string& source, const ModelRequest& request,
                     std::ostream& log) {
  Models m;
  const bool normals = has_vertex_normals(mesh);
  if (request.geodesics) {
    m.geodesics = *request.geodesics;
    if (m.geodesics != GeodesicModel::kFlat && !normals)
      throw Error(source + ": --geodesics " + geodesic_model_name(m.geodesics) +
                  " needs vertex normals, and this mesh has none (an older .bases file?); use "
                  "--geodesics flat");
  } else if (normals) {
    m.geodesics = GeodesicModel::kSmooth;
  } else {
    log << "spacetrace: " << source
        << " carries no vertex normals (a version-1 .bases file, or a mesh without them): flat "
           "geodesics will be used\n";
  }
  const bool jacobians = has_vertex_jacobians(mesh);
  const LaunchModel asked = request.launch.value_or(LaunchModel::kSmooth);
  if (asked == LaunchModel::kSmooth && jacobians) {
    m.launch = LaunchModel::kSmooth;
  } else if (asked == LaunchModel::kSmooth && request.launch) {
    log << "spacetrace: " << source
        << " carries no vertex Jacobians; launching along the start tet's affine map\n";
  }
  return m;
}

PackedMesh load_checked_mesh(const std::string& path, bool check, std::ostream& log) {
  LoadReporter reporter(log, path, &log == &std::cerr && isatty(STDERR_FILENO));
  TracerMeshOptions options;
  options.check = check;
  options.progress = reporter.callback();
  try {
    PackedMesh mesh = load_tracer_mesh(path, options);
    reporter.finish();
    return mesh;
  } catch (const MeshCheckFailed& e) {
    throw Error(std::string(e.what()) + " (`spacemesh check` shows the report; --no-check traces " +
                "it anyway)");
  }
}

}  // namespace spacemesh::app
