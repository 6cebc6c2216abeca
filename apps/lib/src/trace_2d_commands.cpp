#include "spacemesh/app/trace_2d_commands.h"

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "spacemesh/app/options.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_2d_io.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/view2d.h"
#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/numbers.h"
#include "trace_support.h"

namespace spacemesh::app {

namespace {

int components(const std::string& text) {
  return text.empty() ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.end(), ','));
}

// "X,Y". A vector of the wrong shape is a usage error, as it is for the 3D commands
// (SpacetraceCli.ExitCodesSeparateUsageFromInvalidInput); the message says which shape the file
// takes.
Vec2 parse_vec2(const std::string& text, const std::string& flag, const std::string& mesh) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  if (parts.size() == 3)
    throw Error(flag + " " + text + " has 3 components, but " + mesh +
                    " is a 2D space-mesh: it takes X,Y (a chart point or vector of the surface)",
                ErrorKind::kUsage);
  if (parts.size() != 2)
    throw Error(flag + " on a 2D space-mesh expects X,Y (2 components), got '" + text + "'",
                ErrorKind::kUsage);
  return {parse_finite(parts[0], flag, ErrorKind::kUsage),
          parse_finite(parts[1], flag, ErrorKind::kUsage)};
}

// --device on a 2D space-mesh: cpu walks the kernel in double, opencl (or auto, where a device is
// found) in float (walk2d.cl). --precision follows the device there, so it is refused.
DeviceSpec device_2d(const std::string& device, bool precision_given, const std::string& mesh) {
  if (precision_given)
    throw Error("--precision does not apply to a 2D space-mesh (" + mesh +
                    "): --device cpu walks in double, --device opencl in float",
                ErrorKind::kUsage);
  return parse_flag("device", "--device", [&] { return parse_device_spec(device); });
}

// --geodesics on a 2D space-mesh: flat, or smooth (the default). The smooth model walks with the
// mesh's exact vertex normals and launches along the exact tangent where it has Jacobians; on a
// mesh without normals (an imported surface, an older file) it estimates them, and says so.
// --launch follows --geodesics here, so it is refused.
void set_geodesics_2d(SurfaceWalker& walker, const std::string& geodesics, bool launch_given,
                      const std::string& mesh, std::ostream& log) {
  if (launch_given)
    throw Error("--launch does not apply to a 2D space-mesh (" + mesh +
                    "): --geodesics smooth launches along the exact tangent where the mesh has "
                    "vertex Jacobians, --geodesics flat through the start triangle's affine map",
                ErrorKind::kUsage);
  if (!geodesics.empty() && geodesics != "flat" && geodesics != "smooth")
    throw Error("--geodesics " + geodesics + " on a 2D space-mesh: expected flat or smooth",
                ErrorKind::kUsage);
  const Geodesics2D model = geodesics == "flat" ? Geodesics2D::kFlat : Geodesics2D::kSmooth;
  walker.set_geodesics(model);
  if (model == Geodesics2D::kSmooth && !walker.has_exact_normals())
    log << "spacetrace: " << mesh
        << " carries no vertex normals; smooth geodesics use normals estimated from its "
           "triangles (area-weighted; none at creases, where they walk flat)\n";
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A 2D space-mesh file: a 2D .vtu (field data dim = 2) or a 2D .bases file (its own magic
// number, whatever the file is called). A file named .bases2d (what generate --dim 2 suggests)
// is taken as 2D even when it is missing, empty or cut short, so the 2D reader names the fault.
bool is_mesh_2d(const std::string& path) {
  const std::string suffix = ".bases2d";
  const bool named_2d = path.size() >= suffix.size() &&
                        path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return named_2d || is_vtu_2d(path) || is_bases_2d(path);
}

// A 2D mesh is read and checked before tracing, as the 3D loader does: a failed check is invalid
// input, not something to walk across. A 2D .bases file holds the whole mesh (chart, embedding,
// boundaries, periods) and its reader runs the same checks as part of its validation, so
// --no-check cannot skip them there.
SpaceMesh2D load_checked_2d(const std::string& path, bool check) {
  if (is_bases_2d(path) || !is_vtu_2d(path)) return read_bases_2d(path);  // a .bases2d name
  SpaceMesh2D mesh = read_vtu_2d(path);
  if (check) {
    const Check2DReport report = check_space_mesh_2d(mesh);
    if (!report.passed())
      throw Error(path + ": the 2D mesh fails its checks (`spacemesh check` shows the report; " +
                  "--no-check traces it anyway)");
  }
  return mesh;
}

// "X,Y,Z" on an imported surface, which has no chart: an R^3 point or vector.
Vec3 parse_vec3(const std::string& text, const std::string& flag) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  if (parts.size() != 3)
    throw Error(flag + " on an imported surface (a 2D space-mesh without a chart) expects X,Y,Z " +
                    "in R^3, got '" + text + "'",
                ErrorKind::kUsage);
  return {parse_finite(parts[0], flag, ErrorKind::kUsage),
          parse_finite(parts[1], flag, ErrorKind::kUsage),
          parse_finite(parts[2], flag, ErrorKind::kUsage)};
}

// Where a ray starts on a 2D mesh and which way it goes, in the mesh's own terms: a chart point
// and chart vector (X,Y and DX,DY), or, on an imported surface (no chart), an R^3 point and
// vector (X,Y,Z and DX,DY,DZ): the surface point nearest to it, and the vector projected onto
// that point's triangle. A point farther from the surface than its longest edge is off it.
class Launch2D {
 public:
  Launch2D(const SurfaceWalker& walker, const std::string& from, const std::string& dir,
           const std::string& mesh_path, const std::string& from_flag = "--from",
           const std::string& dir_flag = "--dir")
      : walker_(walker), chart_(has_chart_2d(walker.mesh())) {
    const std::string off = from_flag + " " + from + " is off the surface (";
    if (chart_) {
      from_ = parse_vec2(from, from_flag, mesh_path);
      dir_ = parse_vec2(dir, dir_flag, mesh_path);
      if (dir_[0] == 0 && dir_[1] == 0)
        throw Error(dir_flag + " must not be the zero vector", ErrorKind::kUsage);
      if (!walker.locate(from_))
        throw Error(off + "outside the chart domain of " + mesh_path + ")");
      return;
    }
    const Vec3 p = parse_vec3(from, from_flag);
    dir3_ = parse_vec3(dir, dir_flag);
    if (dir3_[0] == 0 && dir3_[1] == 0 && dir3_[2] == 0)
      throw Error(dir_flag + " must not be the zero vector", ErrorKind::kUsage);
    at_ = *walker.locate_embedding(p);
    const double distance = norm(sub(walker.embedding_point(at_), p));
    if (distance > walker.mesh().max_edge)
      throw Error(off + "the nearest point of " + mesh_path + " is " + format_number(distance) +
                  " away, more than its longest edge, " + format_number(walker.mesh().max_edge) +
                  ")");
  }

  Ray2DHit trace(double turn, int max_steps,
                 const std::function<void(const SurfacePoint&, double)>& visit = {}) const {
    return chart_ ? walker_.trace_turned(from_, dir_, turn, max_steps, visit)
                  : walker_.trace_embedded(at_, dir3_, turn, max_steps, visit);
  }
  // The ray `trace` walks, for a batch walker (the start is on the surface: checked above).
  SurfaceRay ray(double turn) const {
    return *(chart_ ? walker_.launch(from_, dir_, turn)
                    : walker_.launch_embedded(at_, dir3_, turn));
  }

 private:
  const SurfaceWalker& walker_;
  bool chart_;
  Vec2 from_{}, dir_{};
  SurfacePoint at_;
  Vec3 dir3_{};
};

void refuse_3d(const std::string& mesh, const std::string& from) {
  if (components(from) == 2)
    throw Error(mesh + " is a 3D space-mesh, but --from " + from +
                    " has 2 components (a start on a 2D space); a 3D mesh takes X,Y,Z",
                ErrorKind::kUsage);
}

nlohmann::ordered_json hit_json(const SpaceMesh2D& mesh, const Ray2DHit& hit) {
  nlohmann::ordered_json j;
  j["status"] = ray_2d_status_name(hit.status);
  if (hit.status == Ray2DStatus::kOutside) {
    j["hit"] = nullptr;
    j["direction"] = nullptr;
  } else {
    nlohmann::ordered_json boundary = nullptr;
    if (hit.status == Ray2DStatus::kBoundary && hit.boundary >= 0)
      boundary = static_cast<size_t>(hit.boundary) < mesh.boundary_names.size()
                     ? nlohmann::ordered_json(mesh.boundary_names[hit.boundary])
                     : nlohmann::ordered_json(hit.boundary);
    // An imported surface has no chart: its points and directions are R^3 only.
    const bool chart = has_chart_2d(mesh);
    const nlohmann::ordered_json chart_point =
        chart ? nlohmann::ordered_json{hit.chart[0], hit.chart[1]} : nlohmann::ordered_json();
    j["hit"] = {{"chart", chart_point},
                {"embedding", {hit.embedding[0], hit.embedding[1], hit.embedding[2]}},
                {"boundary", boundary},
                {"triangle", hit.at.triangle}};
    const Vec2& c = hit.chart_direction;
    const Vec3& e = hit.embedding_direction;
    if (chart ? (c[0] == 0 && c[1] == 0) : (e[0] == 0 && e[1] == 0 && e[2] == 0))
      j["direction"] = nullptr;
    else if (chart)
      j["direction"] = {{"chart", {c[0], c[1]}}, {"embedding", {e[0], e[1], e[2]}}};
    else
      j["direction"] = {{"chart", nullptr}, {"embedding", {e[0], e[1], e[2]}}};
  }
  j["length"] = hit.length;
  j["crossings"] = hit.crossings;
  return j;
}

std::string hit_text(const SpaceMesh2D& mesh, const Ray2DHit& hit) {
  std::ostringstream s;
  s << std::setprecision(10) << ray_2d_status_name(hit.status);
  if (hit.status == Ray2DStatus::kOutside) return s.str() + ": the start point is off the surface";
  if (hit.status == Ray2DStatus::kBoundary && hit.boundary >= 0 &&
      static_cast<size_t>(hit.boundary) < mesh.boundary_names.size())
    s << " " << mesh.boundary_names[hit.boundary];
  s << " at";
  if (has_chart_2d(mesh)) s << " chart (" << hit.chart[0] << ", " << hit.chart[1] << "),";
  s << " R^3 (" << hit.embedding[0] << ", " << hit.embedding[1] << ", " << hit.embedding[2]
    << "), length " << hit.length << ", " << hit.crossings << " crossings";
  return s.str();
}

// The walked paths as polylines at their chart and R^3 positions.
std::vector<SurfacePolyline> polylines(const SurfaceWalker& walker,
                                       const std::vector<SurfacePath>& paths) {
  std::vector<SurfacePolyline> lines(paths.size());
  for (size_t n = 0; n < paths.size(); ++n) {
    for (const SurfacePoint& p : paths[n].points) {
      lines[n].chart.push_back(walker.chart_point(p));
      lines[n].embedding.push_back(walker.embedding_point(p));
    }
    lines[n].length = paths[n].lengths;
  }
  return lines;
}

// --device on 2D path and fan: the CPU (double) unless --device is given; fans of a few thousand
// rays walk faster on the CPU than on PoCL here (docs/spaces_2d.md, "Paths and fans on OpenCL").
DeviceSpec path_device_2d(const std::string& device, const std::string& mesh) {
  DeviceSpec spec;
  spec.kind = DeviceSpec::Kind::kCpu;
  if (!device.empty()) spec = device_2d(device, false, mesh);
  return spec;
}

// Walks the launched rays on the device, recording every crossing, and says on `log` where they
// walked and whether any path overflowed the device's first buffers (they are walked again).
std::vector<SurfacePath> trace_paths(const SurfaceWalker& walker, const DeviceSpec& device,
                                     const std::vector<SurfaceRay>& rays, int max_steps,
                                     std::ostream& log) {
  const auto notice = [&log](const std::string& text) { log << "spacetrace: " << text << "\n"; };
  const auto setup_start = std::chrono::steady_clock::now();
  const std::unique_ptr<SurfaceRayWalker> walking = make_surface_ray_walker(walker, device, notice);
  const double setup = seconds_since(setup_start);
  const auto walk_start = std::chrono::steady_clock::now();
  std::vector<SurfacePath> paths = walking->trace(rays, max_steps);
  const double walk = seconds_since(walk_start);
  const SurfacePathBuffers buffers = walking->last_path_buffers();
  if (buffers.overflowed > 0)
    log << "spacetrace: " << buffers.overflowed << " of " << rays.size()
        << " paths had more points than the device's first buffers hold (" << buffers.capacity
        << " per ray); they were walked again with room for " << buffers.rerun_capacity << "\n";
  log << "spacetrace: walked " << rays.size() << " paths on " << walking->description() << " in "
      << format_number(walk) << " s (" << format_number(rays.size() / std::max(walk, 1e-9))
      << " paths/s; walker set up in " << format_number(setup) << " s)\n";
  return paths;
}

}  // namespace

bool ray_is_2d(const RayCommand& command) {
  if (is_mesh_2d(command.mesh)) return true;
  refuse_3d(command.mesh, command.from);
  return false;
}

bool path_is_2d(const PathCommand& command) {
  if (is_mesh_2d(command.mesh)) return true;
  refuse_3d(command.mesh, command.from);
  return false;
}

void run_ray_2d(const RayCommand& command, std::ostream& out, std::ostream& log) {
  require_positive_steps(command.max_steps, "--max-steps");
  const bool many = !command.rays_file.empty();
  if (many && (!command.from.empty() || !command.dir.empty()))
    throw Error("ray takes either --from/--dir or --rays, not both", ErrorKind::kUsage);
  if (!many && (command.from.empty() || command.dir.empty()))
    throw Error("ray needs --from X,Y and --dir DX,DY (or --rays FILE) on a 2D space-mesh",
                ErrorKind::kUsage);
  const DeviceSpec device = device_2d(command.device, !command.precision.empty(), command.mesh);
  // A single ray's vectors are parsed before the mesh is read (a usage error comes first), but on
  // an imported surface they have 3 components, which only the mesh can tell.
  if (!many && components(command.from) != 3) {
    parse_vec2(command.from, "--from", command.mesh);
    parse_vec2(command.dir, "--dir", command.mesh);
  }
  std::vector<std::vector<std::string>> lines;
  if (many) {
    std::ifstream in(command.rays_file);
    if (!in) throw Error(command.rays_file + ": cannot open the rays file");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      std::istringstream fields(line);
      std::vector<std::string> words;
      for (std::string w; fields >> w;) words.push_back(w);
      if (words.empty())
        throw Error(command.rays_file + ":" + std::to_string(number) + ": empty line");
      lines.push_back(words);
    }
  }
  const SpaceMesh2D mesh = load_checked_2d(command.mesh, !command.no_check);
  SurfaceWalker walker(mesh);
  walker.set_max_length(checked_max_length(command.max_length));
  set_geodesics_2d(walker, command.geodesics, !command.launch.empty(), command.mesh, log);
  const bool chart = has_chart_2d(mesh);
  const auto notice = [&log](const std::string& text) { log << "spacetrace: " << text << "\n"; };
  // The device is set up after the input is read: a bad start or line fails before that work.
  if (!many) {
    const Launch2D launch(walker, command.from, command.dir, command.mesh);
    const std::unique_ptr<SurfaceRayWalker> rays = make_surface_ray_walker(walker, device, notice);
    const Ray2DHit hit = rays->walk({launch.ray(0)}, command.max_steps)[0];
    out << (command.json ? hit_json(mesh, hit).dump() : hit_text(mesh, hit)) << "\n";
    return;
  }
  // Every line is read and launched first, then all are walked in one batch; a start off the
  // surface is reported as such (status outside) in its place.
  std::vector<SurfaceRay> launched;
  std::vector<int> launched_line(lines.size(), -1);
  for (size_t number = 1; number <= lines.size(); ++number) {
    const std::vector<std::string>& words = lines[number - 1];
    const std::string where = command.rays_file + ":" + std::to_string(number);
    const size_t expected = chart ? 4 : 6;
    if (words.size() != expected)
      throw Error(where + ": expected " +
                  (chart ? std::string("'x y dx dy' (a 2D space-mesh)")
                         : std::string("'x y z dx dy dz' (an imported surface, in R^3)")) +
                  ", got " + std::to_string(words.size()) + " fields");
    std::vector<double> v;
    for (const std::string& w : words) v.push_back(parse_finite(w, where));
    std::optional<SurfaceRay> ray;
    if (chart) {
      ray = walker.launch({v[0], v[1]}, {v[2], v[3]}, 0);
    } else {
      // A start farther from the surface than its longest edge is off it, as for --from.
      const SurfacePoint at = *walker.locate_embedding({v[0], v[1], v[2]});
      if (norm(sub(walker.embedding_point(at), {v[0], v[1], v[2]})) <= mesh.max_edge)
        ray = walker.launch_embedded(at, {v[3], v[4], v[5]}, 0);
    }
    if (ray) {
      launched_line[number - 1] = static_cast<int>(launched.size());
      launched.push_back(*ray);
    }
  }
  const std::unique_ptr<SurfaceRayWalker> rays = make_surface_ray_walker(walker, device, notice);
  const std::vector<Ray2DHit> hits = rays->walk(launched, command.max_steps);
  for (size_t n = 0; n < lines.size(); ++n) {
    const Ray2DHit hit = launched_line[n] >= 0 ? hits[launched_line[n]] : Ray2DHit{};
    out << (command.json ? hit_json(mesh, hit).dump() : hit_text(mesh, hit)) << "\n";
  }
}

void run_path_2d(const PathCommand& command, std::ostream& log) {
  require_positive_steps(command.max_steps, "--max-steps");
  const DeviceSpec device = path_device_2d(command.device, command.mesh);
  if (components(command.from) != 3) {  // usage errors before the mesh is read
    parse_vec2(command.from, "--from", command.mesh);
    parse_vec2(command.dir, "--dir", command.mesh);
  }
  const SpaceMesh2D mesh = load_checked_2d(command.mesh, !command.no_check);
  SurfaceWalker walker(mesh);
  walker.set_max_length(checked_max_length(command.max_length));
  set_geodesics_2d(walker, command.geodesics, !command.launch.empty(), command.mesh, log);
  const Launch2D launch(walker, command.from, command.dir, command.mesh);
  const std::vector<SurfacePath> paths =
      trace_paths(walker, device, {launch.ray(0)}, command.max_steps, log);
  write_polylines_2d(polylines(walker, paths), command.output);
  log << "spacetrace: wrote " << command.output << "\n";
}

bool render_is_2d(const RenderCommand& command) {
  return command.scene.empty() && !command.mesh.empty() && is_mesh_2d(command.mesh);
}

void run_render_2d(const RenderCommand& command, std::ostream& log) {
  // The 3D render's flags that mean nothing on a surface: refused by name, not ignored.
  for (const char* flag :
       {"--up", "--hits", "--samples", "--sky-rotate", "--shade", "--precision", "--max-memory"})
    if (command.given.count(flag))
      throw Error(std::string(flag) + " does not apply to a 2D space-mesh (render of " +
                      command.mesh + " takes --eye X,Y, --look DX,DY, --fov, --size, --camera " +
                      "pinhole|panorama, --geodesics, --device, --max-steps, --no-check and -o)",
                  ErrorKind::kUsage);
  require_positive_steps(command.max_steps, "--max-steps");
  if (command.eye.empty() || command.look.empty())
    throw Error("render on a 2D space-mesh needs --eye X,Y and --look DX,DY", ErrorKind::kUsage);
  if (command.output.empty()) throw Error("render needs -o out.png", ErrorKind::kUsage);
  if (command.camera != "pinhole" && command.camera != "panorama")
    throw Error("--camera " + command.camera +
                    " does not apply to a 2D space-mesh: its view is a strip (pinhole, with "
                    "--fov) or the full circle (panorama)",
                ErrorKind::kUsage);
  // A 2D view is a few hundred rays, fewer than an OpenCL program build is worth: without
  // --device it walks on the CPU, in double (docs/spaces_2d.md has the measurement).
  DeviceSpec device;
  device.kind = DeviceSpec::Kind::kCpu;
  if (command.given.count("--device")) device = device_2d(command.device, false, command.mesh);
  View2DOptions options;
  options.eye = parse_vec2(command.eye, "--eye", command.mesh);
  options.look = parse_vec2(command.look, "--look", command.mesh);
  if (options.look[0] == 0 && options.look[1] == 0)
    throw Error("--look must not be the zero vector", ErrorKind::kUsage);
  const bool panorama = command.camera == "panorama";
  if (panorama && command.given.count("--fov"))
    throw Error("--fov does not apply to --camera panorama (it sees all 360 degrees)",
                ErrorKind::kUsage);
  options.fov_degrees = panorama ? 360 : command.fov_degrees;
  if (!(options.fov_degrees > 0 && options.fov_degrees <= 360))
    throw Error("--fov must be in (0, 360] degrees on a 2D space-mesh", ErrorKind::kUsage);
  // A strip: unless --size is given, 640 columns by 64 rows (the 3D default is 640x480).
  const ImageSize size =
      parse_size(command.given.count("--size") ? command.size : "640x64", "--size");
  options.width = size.width;
  options.height = size.height;
  options.max_steps = command.max_steps;
  AtomicOutput image_output(command.output);  // a bad output path fails before any work
  try {
    image_format_for_path(command.output);
  } catch (const Error& e) {
    throw Error(std::string("-o ") + e.what(), ErrorKind::kUsage);
  }
  const SpaceMesh2D mesh = load_checked_2d(command.mesh, !command.no_check);
  if (!has_chart_2d(mesh))
    throw Error(command.mesh +
                ": render draws the 1D view from a chart point, and an imported surface has no "
                "chart (trace it with ray, path or fan and R^3 points: --from X,Y,Z)");
  SurfaceWalker walker(mesh);
  set_geodesics_2d(walker, command.geodesics, command.given.count("--launch") > 0, command.mesh,
                   log);
  if (!walker.locate(options.eye))
    throw Error("--eye " + command.eye + " is off the surface (outside the chart domain of " +
                command.mesh + ")");
  const auto notice = [&log](const std::string& text) { log << "spacetrace: " << text << "\n"; };
  const auto setup_start = std::chrono::steady_clock::now();
  const std::unique_ptr<SurfaceRayWalker> rays = make_surface_ray_walker(walker, device, notice);
  const double setup = seconds_since(setup_start);
  const auto walk_start = std::chrono::steady_clock::now();
  const View2D view = render_view_2d(walker, options, rays.get());
  const double walk = seconds_since(walk_start);
  write_image(view.image, image_output);
  image_output.commit();
  int hits = 0;
  for (const Ray2DHit& h : view.columns) hits += h.status == Ray2DStatus::kBoundary;
  log << "spacetrace: wrote " << command.output << " (" << options.width << " rays, " << hits
      << " reached a boundary)\n";
  log << "spacetrace: walked " << options.width << " rays on " << rays->description() << " in "
      << format_number(walk) << " s (" << format_number(options.width / std::max(walk, 1e-9))
      << " rays/s; walker set up in " << format_number(setup) << " s)\n";
}

void run_fan(const FanCommand& command, std::ostream& log) {
  require_positive_steps(command.max_steps, "--max-steps");
  if (command.count < 1 || command.count > 100000)
    throw Error("--count must be between 1 and 100000, got " + std::to_string(command.count),
                ErrorKind::kUsage);
  if (!(command.spread_deg >= 0 && command.spread_deg <= 360))
    throw Error("--spread must be between 0 and 360 degrees", ErrorKind::kUsage);
  if (is_bases_3d(command.mesh))
    throw Error(command.mesh +
                ": is a 3D .bases file; fan draws geodesics on a 2D space-mesh (a 2D .vtu or 2D "
                ".bases file from spacemesh generate --dim 2)");
  if (!is_mesh_2d(command.mesh))
    throw Error(command.mesh +
                ": fan draws geodesics on a 2D space-mesh (a 2D .vtu or 2D .bases file from "
                "spacemesh generate --dim 2); this is not one");
  const DeviceSpec device = path_device_2d(command.device, command.mesh);
  if (components(command.from) != 3) {  // usage errors before the mesh is read
    parse_vec2(command.from, "--from", command.mesh);
    parse_vec2(command.dir, "--dir", command.mesh);
  }
  const SpaceMesh2D mesh = load_checked_2d(command.mesh, true);
  SurfaceWalker walker(mesh);
  walker.set_max_length(checked_max_length(command.max_length));
  set_geodesics_2d(walker, command.geodesics, false, command.mesh, log);
  const Launch2D launch(walker, command.from, command.dir, command.mesh);
  std::vector<SurfaceRay> rays;
  const double spread = command.spread_deg * M_PI / 180;
  for (int i = 0; i < command.count; ++i) {
    const double turn = command.count == 1 ? 0 : -0.5 * spread + spread * i / (command.count - 1);
    rays.push_back(launch.ray(turn));
  }
  const std::vector<SurfacePath> paths = trace_paths(walker, device, rays, command.max_steps, log);
  write_polylines_2d(polylines(walker, paths), command.output);
  log << "spacetrace: wrote " << command.count << " geodesics to " << command.output << "\n";
}

}  // namespace spacemesh::app
