#include "trace_support.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "spacemesh/app/trace_commands.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"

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

void parse_layout(const std::string& layout, ModelRequest& request, bool objects) {
  if (layout.empty()) return;
  request.layout = parse_flag("layout", "--layout", [&] { return parse_walk_layout(layout); });
  if (request.layout == WalkLayout::kBases) return;
  if (request.geodesics && *request.geodesics != GeodesicModel::kFlat)
    throw Error(std::string("--layout compact walks flat geodesics only, not --geodesics ") +
                    geodesic_model_name(*request.geodesics) +
                    " (use --geodesics flat, or --layout bases)",
                ErrorKind::kUsage);
  if (objects)
    throw Error(
        "--layout compact walks no objects, and --scene has some (use --layout bases, or a scene "
        "without objects)",
        ErrorKind::kUsage);
}

Models choose_models(const PackedMesh& mesh, const std::string& source, const ModelRequest& request,
                     std::ostream& log) {
  Models m;
  const bool normals = has_vertex_normals(mesh);
  if (!request.geodesics && request.layout == WalkLayout::kCompact) {
    log << "spacetrace: --layout compact walks flat geodesics: using --geodesics flat\n";
  } else if (request.geodesics) {
    m.geodesics = *request.geodesics;
    // The connection model needs the space's metric, not normals (the walker builds its records
    // from the named space and says so if it cannot).
    if (m.geodesics != GeodesicModel::kFlat && m.geodesics != GeodesicModel::kConnection &&
        !normals)
      throw Error(source + ": --geodesics " + geodesic_model_name(m.geodesics) +
                  " needs vertex normals, and this mesh has none (" +
                  (mesh.has_embedding()
                       ? "an older .bases file?"
                       : "an edge-length mesh has no embedding to take them from") +
                  "); use --geodesics flat");
    if (m.geodesics == GeodesicModel::kSmoothQuadratic) {
      // Refused here, naming the mesh, rather than when the walker builds its records.
      try {
        bool thread_safe = true;
        (void)exact_chart_normal(mesh, &thread_safe);
      } catch (const Error& e) {
        throw Error(source + ": --" + e.what() + "; use --geodesics smooth (or flat)");
      }
    }
  } else {
    // The library decides (the connection where it is measured best, else smooth-quadratic, else
    // smooth, else flat), without the connection where this command cannot walk it; a fallback
    // says why.
    std::string refused = request.connection_refused;
    if (refused.empty() && request.launch == LaunchModel::kSmooth) refused = kSmoothLaunchRefused;
    const GeodesicChoice choice = default_geodesic_model(mesh, refused);
    m.geodesics = choice.model;
    if (!choice.reason.empty()) log << "spacetrace: " << source << ": " << choice.reason << "\n";
  }
  const bool jacobians = has_vertex_jacobians(mesh);
  if (m.geodesics == GeodesicModel::kConnection) {
    // The library's rule (require_launch_fits; chart_ray and Camera apply it too): the connection
    // launches chart-linearly. Refused here, naming the mesh and the flag, before any ray is made.
    if (request.launch) {
      try {
        require_launch_fits(*request.launch, m.geodesics, "--launch");
      } catch (const Error& e) {
        throw Error(source + ": " + e.what() + "; use --launch affine, or leave --launch out",
                    e.kind());
      }
    }
    m.launch = LaunchModel::kAffine;
    return m;
  }
  const LaunchModel asked = request.launch.value_or(LaunchModel::kSmooth);
  if (asked == LaunchModel::kSmooth && jacobians) {
    m.launch = LaunchModel::kSmooth;
  } else if (asked == LaunchModel::kSmooth && request.launch) {
    log << "spacetrace: " << source
        << " carries no vertex Jacobians; launching along the start tet's affine map"
        << (mesh.has_embedding() ? "" : " (orthonormal in the tet's metric, from its edge lengths)")
        << "\n";
  }
  return m;
}

void add_view_options(CLI::App* command, std::string& camera, int& samples,
                      std::string& sky_rotate) {
  command
      ->add_option("--camera", camera,
                   "pinhole | panorama (equirectangular 360x180, --fov unused; use a 2:1 --size) | "
                   "fisheye (equidistant circle of diameter min(W,H) spanning --fov, up to 360; "
                   "black outside)")
      ->capture_default_str();
  command
      ->add_option("--samples", samples,
                   "rays per pixel on a stratified grid (4 = 2x2, 6 = 2x3), averaged in linear "
                   "light; 1.." +
                       std::to_string(kMaxSamples))
      ->capture_default_str();
  command->add_option("--sky-rotate", sky_rotate,
                      "turn the texture sky: DEG about +z (yaw), or YAW,PITCH,ROLL in degrees");
}

Projection parse_camera(const std::string& camera, std::optional<double> fov_degrees) {
  const Projection projection =
      parse_flag("camera", "--camera", [&] { return parse_projection(camera, "camera"); });
  if (!fov_degrees) return projection;
  const double fov = *fov_degrees;
  if (projection == Projection::kPinhole && !(fov > 0 && fov < 180))
    throw Error("--fov must be between 0 and 180 degrees (exclusive), got " + std::to_string(fov) +
                    " for the pinhole camera; wider views need --camera fisheye (--fov up to 360) "
                    "or --camera panorama",
                ErrorKind::kUsage);
  if (projection == Projection::kFisheye && !(fov > 0 && fov <= 360))
    throw Error("--fov must be over 0 and at most 360 degrees for --camera fisheye, got " +
                    std::to_string(fov),
                ErrorKind::kUsage);
  return projection;
}

int checked_samples(int samples) {
  return spacemesh::checked_samples(samples, "--samples");
}

std::array<double, 3> parse_sky_rotate(const std::string& sky_rotate, const ShadeChoice& choice) {
  if (sky_rotate.empty()) return {0, 0, 0};
  if (choice.kind != ShadeKind::kTexture)
    throw Error("--sky-rotate " + sky_rotate +
                    " turns the sky images of --shade texture:...; this shade has none",
                ErrorKind::kUsage);
  return parse_sky_rotation(sky_rotate, "--sky-rotate");
}

ReadShade read_shade(const ShadeChoice& choice, const std::array<double, 3>& sky_rotation) {
  ReadShade shade;
  shade.spec.kind = choice.kind;
  shade.spec.sky_yaw_pitch_roll_degrees = sky_rotation;
  if (choice.kind != ShadeKind::kTexture) return shade;
  if (!choice.texture_path.empty()) shade.spec.texture = read_image(choice.texture_path);
  for (const auto& [key, path] : choice.boundary_textures)
    shade.keyed.emplace_back(key, read_image(path));
  return shade;
}

ShadeSpec attach_textures(ReadShade shade, const PackedMesh& mesh, const std::string& source) {
  int32_t boundaries = static_cast<int32_t>(mesh.boundary_names.size());
  for (int32_t id : mesh.face_boundary) boundaries = std::max(boundaries, id + 1);
  for (auto& [key, image] : shade.keyed) {
    int32_t id = -1;
    for (int32_t n = 0; n < static_cast<int32_t>(mesh.boundary_names.size()); ++n)
      if (mesh.boundary_names[n] == key) id = n;
    if (id < 0 && !key.empty() && key.find_first_not_of("0123456789") == std::string::npos &&
        key.size() < 10)
      id = std::stoi(key);
    if (id < 0 || id >= boundaries) {
      std::string known;
      for (int32_t n = 0; n < boundaries; ++n) {
        known += (n ? ", " : "") + std::to_string(n);
        if (n < static_cast<int32_t>(mesh.boundary_names.size()) && !mesh.boundary_names[n].empty())
          known += " (" + mesh.boundary_names[n] + ")";
      }
      throw Error("--shade: " + source + " has no boundary '" + key + "'; its boundaries are " +
                      (known.empty() ? std::string("none") : known),
                  ErrorKind::kUsage);
    }
    if (shade.spec.boundary_textures.count(id))
      throw Error("--shade: boundary " + std::to_string(id) + " of " + source +
                      " is given two images (by id and by name)",
                  ErrorKind::kUsage);
    shade.spec.boundary_textures.emplace(id, std::move(image));
  }
  return std::move(shade.spec);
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
