// The spacetrace subcommands: render, ray and path.
#include "spacemesh/app/trace_commands.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "scene_support.h"
#include "spacemesh/app/options.h"
#include "spacemesh/app/trace_2d_commands.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/path_io.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/connection.h"
#include "spacemesh/tracer/object_shading.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"
#include "spacemesh/util/numbers.h"
#include "spacemesh/util/timing.h"
#include "trace_support.h"

namespace spacemesh::app {

namespace {

std::optional<Precision> precision_of(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return parse_flag("precision", "--precision", [&] { return parse_precision(text); });
}

DeviceSpec device_of(const std::string& text) {
  return parse_flag("device", "--device", [&] { return parse_device_spec(text); });
}

// Prints "traced N/M rays (P%, T s, about L s left)" roughly every 10%, from whichever thread
// reports; the time left is extrapolated from the rate so far.
ProgressCallback progress_printer(std::ostream& log, const std::string& what) {
  struct State {
    std::mutex mutex;
    int decile = -1;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  };
  auto state = std::make_shared<State>();
  return [&log, what, state](size_t done, size_t total) {
    const int decile = total ? static_cast<int>(10 * done / total) : 10;
    std::lock_guard<std::mutex> lock(state->mutex);
    if (decile <= state->decile) return;
    state->decile = decile;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - state->start).count();
    std::ostringstream line;
    line << "spacetrace: " << what << " " << done << "/" << total << " rays (" << 10 * decile
         << "%, " << std::fixed << std::setprecision(1) << elapsed << " s";
    if (done > 0 && done < total)
      line << ", about " << elapsed * static_cast<double>(total - done) / static_cast<double>(done)
           << " s left";
    line << ")\n";
    log << line.str() << std::flush;
  };
}

// A boundary's name for the ray JSON, or its id where the mesh names none.
nlohmann::ordered_json boundary_label(const PackedMesh& mesh, int32_t id) {
  if (id >= 0 && static_cast<size_t>(id) < mesh.boundary_names.size() &&
      !mesh.boundary_names[id].empty())
    return mesh.boundary_names[id];
  return id;
}

nlohmann::ordered_json ray_json(const PackedMesh& mesh, const RayHit& hit,
                                const ObjectIndex* objects = nullptr) {
  nlohmann::ordered_json j;
  j["status"] = ray_status_name(hit.status);
  if (hit.status == RayStatus::kOutside || hit.base < 0) {
    j["hit"] = nullptr;
  } else {
    const Vec3 c = chart_point(mesh, hit.base, hit.position);
    const Vec4 e = embedding_point(mesh, hit.base, hit.position);
    // A metric space has no embedding: "embedding" is null there.
    j["hit"] = {
        {"chart", {c[0], c[1], c[2]}},
        {"embedding", mesh.has_embedding() ? nlohmann::ordered_json{e[0], e[1], e[2], e[3]}
                                           : nlohmann::ordered_json(nullptr)},
        {"boundary", hit.status == RayStatus::kBoundary ? boundary_label(mesh, hit.boundary_id)
                                                        : nlohmann::ordered_json(nullptr)},
        {"tet", hit.base / kBasesPerTet}};
    if (hit.status == RayStatus::kObject && objects)
      add_object_hit_json(mesh, *objects, hit, j["hit"]);
  }
  const TangentDirection exit = exit_direction(mesh, hit);
  const Vec4& d = exit.embedding;
  if (j["hit"].is_null() || (d[0] == 0 && d[1] == 0 && d[2] == 0 && d[3] == 0)) {
    j["direction"] = nullptr;
  } else {
    const Vec3& c = exit.chart;
    j["direction"] = {
        {"chart", {c[0], c[1], c[2]}},
        {"embedding", mesh.has_embedding() ? nlohmann::ordered_json{d[0], d[1], d[2], d[3]}
                                           : nlohmann::ordered_json(nullptr)}};
  }
  j["length"] = hit.length;
  j["crossings"] = hit.crossings;
  return j;
}

std::string ray_text(const PackedMesh& mesh, const RayHit& hit,
                     const ObjectIndex* objects = nullptr) {
  std::ostringstream s;
  s << std::setprecision(10) << ray_status_name(hit.status);
  if (hit.status == RayStatus::kOutside) {
    s << ": the start point is outside the mesh";
    return s.str();
  }
  if (hit.base < 0) {  // a zero direction inside the mesh: nothing was traced
    s << ": the direction is the zero vector";
    return s.str();
  }
  const Vec3 c = chart_point(mesh, hit.base, hit.position);
  const Vec4 e = embedding_point(mesh, hit.base, hit.position);
  if (hit.status == RayStatus::kBoundary) s << " " << boundary_label(mesh, hit.boundary_id).dump();
  if (hit.status == RayStatus::kObject && objects)
    s << " '" << objects->objects[static_cast<size_t>(hit.object)].name << "'";
  s << " at chart (" << c[0] << ", " << c[1] << ", " << c[2] << ")";
  if (mesh.has_embedding())
    s << ", R^4 (" << e[0] << ", " << e[1] << ", " << e[2] << ", " << e[3] << ")";
  s << ", tet " << hit.base / kBasesPerTet << "; length " << hit.length << ", " << hit.crossings
    << " crossings";
  return s.str();
}

}  // namespace

RenderOptions render_options(const RenderCommand& command_line) {
  RenderCommand command = command_line;
  std::optional<Scene> scene;
  if (!command.scene.empty()) {
    scene = load_scene(command.scene);
    apply_scene(*scene, command);
  }
  if (command.eye.empty() || command.look.empty())
    throw Error(std::string("render needs ") +
                    (command.eye.empty() ? "--eye X,Y,Z" : "--look DX,DY,DZ") +
                    " (or the camera of a --scene file)",
                ErrorKind::kUsage);
  if (command.output.empty()) throw Error("render needs -o out.png", ErrorKind::kUsage);
  if (!command.hits.empty()) {
    if (std::filesystem::path(command.hits).extension() != ".exr")
      throw Error("--hits " + command.hits +
                      ": the per-pixel layers are written as OpenEXR; name the file .exr",
                  ErrorKind::kUsage);
    if (std::filesystem::path(command.hits).lexically_normal() ==
        std::filesystem::path(command.output).lexically_normal())
      throw Error("--hits and -o name the same file, " + command.output, ErrorKind::kUsage);
  }
  RenderOptions options;
  require_positive_steps(command.max_steps, "--max-steps");
  options.max_steps = command.max_steps;
  options.max_length = checked_max_length(command.max_length);
  options.shade = parse_shade(command.shade, "--shade");
  const ImageSize size = parse_size(command.size, "--size");
  options.camera.eye = parse_vec3(command.eye, "--eye");
  options.camera.look = parse_vec3(command.look, "--look");
  options.camera.up = parse_vec3(command.up, "--up");
  options.camera.fov_degrees = command.fov_degrees;
  options.camera.projection = parse_camera(command.camera, command.fov_degrees);
  options.samples = checked_samples(command.samples);
  options.sky_rotation = parse_sky_rotate(command.sky_rotate, options.shade);
  options.camera.width = size.width;
  options.camera.height = size.height;
  options.precision = precision_of(command.precision);
  options.memory_limit = command.max_memory.empty()
                             ? default_memory_limit()
                             : parse_memory_size(command.max_memory, "--max-memory");
  const SpaceSource space = scene_space(command.mesh, scene ? &*scene : nullptr, "render");
  options.mesh = space.mesh;
  options.space_spec = space.spec;
  if (scene) options.objects = scene->objects;
  options.output = command.output;
  options.hits = command.hits;
  options.device = device_of(command.device);
  ModelRequest models = parse_models(command.geodesics, command.launch);
  parse_layout(command.layout, models, !options.objects.empty());
  options.geodesics = models.geodesics;
  options.launch = models.launch;
  options.layout = models.layout;
  options.check = !command.no_check;
  return options;
}

void run_render(const RenderOptions& options, std::ostream& log) {
  const int width = options.camera.width, height = options.camera.height;
  // Every output is checked (its folder exists, it is not a folder) before anything is read or
  // traced, and written to a temporary file that is moved into place only once all are written:
  // a run writes all of its outputs or none.
  AtomicOutput image_output(options.output);
  // The picture is written in the format its name promises, or refused before any work.
  try {
    image_format_for_path(options.output);
  } catch (const Error& e) {
    throw Error(std::string("-o ") + e.what(), ErrorKind::kUsage);
  }
  std::optional<AtomicOutput> hits_output;
  if (!options.hits.empty()) hits_output.emplace(options.hits);
  // Refused before the mesh is loaded or anything per pixel is allocated.
  // With several samples the layers come from a second, centre-of-pixel pass (its hits too).
  const int samples = options.samples;
  const double layer_bytes_per_pixel =
      options.hits.empty()
          ? 0
          : kHitLayerCount * sizeof(float) * 2 + (samples > 1 ? sizeof(RayHit) : 0);
  require_memory(frame_memory_bytes(width, height, layer_bytes_per_pixel, samples),
                 options.memory_limit,
                 "a " + std::to_string(width) + "x" + std::to_string(height) + " frame" +
                     (samples > 1 ? " of " + std::to_string(samples) + " samples a pixel" : ""),
                 samples > 1 ? "use a smaller --size or fewer --samples" : "use a smaller --size");

  // Read before the mesh is loaded and the frame traced, so a bad texture fails fast.
  ReadShade read = read_shade(options.shade, options.sky_rotation);

  const SpaceSource space{options.mesh, options.space_spec};
  PackedMesh mesh = load_space(space, options.check, log);
  ShadeSpec shade = attach_textures(std::move(read), mesh, space.name());
  const Models models = choose_models(mesh, space.name(),
                                      {options.geodesics, options.launch, options.layout,
                                       options.objects.empty() ? std::string() : kObjectsRefused},
                                      log);
  // The connection model walks in the space's metric: attached here, the camera's frame is made
  // orthonormal in it at the eye, and the walker takes it from the mesh.
  if (models.geodesics == GeodesicModel::kConnection) mesh.metric = connection_metric(mesh);
  CameraSpec camera_spec = options.camera;
  camera_spec.launch = models.launch;
  camera_spec.geodesics = models.geodesics;
  const PointLocator locator(mesh);
  const Camera camera = [&] {
    try {
      return Camera(mesh, locator, camera_spec);
    } catch (const Error& e) {
      throw with_flag_names(e, {{"fov", "--fov"}, {"look", "--look"}, {"up", "--up"}});
    }
  }();
  auto walker = make_walker(
      mesh, options.device, options.precision,
      [&log](const std::string& notice) { log << "spacetrace: " << notice << "\n"; },
      models.geodesics, options.layout);
  const auto objects = attach_objects(mesh, options.objects, *walker, log);
  shade.objects = objects.get();
  log << "spacetrace: rendering " << width << "x" << height;
  if (camera.projection() != Projection::kPinhole)
    log << " " << projection_name(camera.projection());
  if (samples > 1) log << " at " << samples << " samples a pixel";
  log << " on " << walker->description() << ", " << launch_model_name(camera.launch())
      << " launch (geodesics of a spatial slice, not light in spacetime)\n";
  const auto start = std::chrono::steady_clock::now();
  FrameOptions frame;
  frame.max_steps = options.max_steps;
  frame.max_length = options.max_length;
  frame.samples = samples;
  frame.progress = progress_printer(log, "traced");
  const std::vector<RayHit> hits = trace_frame(camera, *walker, frame);
  const double seconds = seconds_since(start);
  const RayStatusCounts counts(hits);
  double crossings = 0;
  for (const RayHit& h : hits) crossings += h.crossings;
  write_image(shade_samples(mesh, hits, width, height, samples, shade), image_output);
  std::vector<AtomicOutput*> outputs = {&image_output};
  if (hits_output) {
    if (samples == 1) {
      write_exr(hit_layers(mesh, hits, width, height), *hits_output);
    } else {
      FrameOptions centres;
      centres.max_steps = options.max_steps;
      centres.max_length = options.max_length;
      write_exr(hit_layers(mesh, trace_frame(camera, *walker, centres), width, height),
                *hits_output);
    }
    outputs.push_back(&*hits_output);
  }
  commit_all(outputs);
  log << "spacetrace: wrote " << options.output << ": " << counts[RayStatus::kBoundary]
      << " boundary, " << counts[RayStatus::kMaxSteps] << " max_steps, "
      << counts[RayStatus::kDegenerate] << " degenerate";
  if (objects) log << ", " << counts[RayStatus::kObject] << " object";
  if (options.max_length > 0) log << ", " << counts[RayStatus::kLength] << " length";
  log << " rays";
  if (counts[RayStatus::kOutside])
    log << " (and " << counts[RayStatus::kOutside] << " outside the fisheye's circle)";
  // The walked rays only: those outside a fisheye's circle cost nothing.
  const double walked = static_cast<double>(hits.size() - counts[RayStatus::kOutside]);
  log << " in " << std::setprecision(3) << seconds << " s (" << walked / std::max(seconds, 1e-9)
      << " rays/s, " << crossings / std::max(seconds, 1e-9) << " crossings/s)\n";
}

void run_ray(const RayCommand& command, std::ostream& out, std::ostream& log) {
  if (ray_is_2d(command)) return run_ray_2d(command, out, log);  // a 2D space-mesh (issue 16)
  require_positive_steps(command.max_steps, "--max-steps");
  const double max_length = checked_max_length(command.max_length);
  const bool many = !command.rays_file.empty();
  if (many && (!command.from.empty() || !command.dir.empty()))
    throw Error("ray takes either --from/--dir or --rays, not both", ErrorKind::kUsage);
  if (!many && (command.from.empty() || command.dir.empty()))
    throw Error("ray needs --from X,Y,Z and --dir DX,DY,DZ (or --rays FILE)", ErrorKind::kUsage);
  const std::optional<Precision> precision = precision_of(command.precision);
  const DeviceSpec device = device_of(command.device);
  ModelRequest request = parse_models(command.geodesics, command.launch);
  std::optional<Scene> scene;
  if (!command.scene.empty()) scene = load_scene(command.scene);
  parse_layout(command.layout, request, scene && !scene->objects.empty());
  if (scene && !scene->objects.empty()) request.connection_refused = kObjectsRefused;
  const SpaceSource space = scene_space(command.mesh, scene ? &*scene : nullptr, "ray");

  // Parse all input before the (possibly slow) mesh load, so bad input fails fast.
  std::vector<std::pair<Vec3, Vec3>> requests;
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
      if (words.size() != 6)
        throw Error(command.rays_file + ":" + std::to_string(number) +
                    ": expected 'x y z dx dy dz', got " + std::to_string(words.size()) + " fields");
      Vec3 from{}, dir{};
      for (int c = 0; c < 3; ++c) {
        const std::string where = command.rays_file + ":" + std::to_string(number);
        from[c] = parse_finite(words[c], where);  // bad file content: invalid input, not usage
        dir[c] = parse_finite(words[c + 3], where);
      }
      requests.emplace_back(from, dir);
    }
  } else {
    requests.emplace_back(parse_vec3(command.from, "--from"), parse_vec3(command.dir, "--dir"));
    const Vec3& d = requests[0].second;
    if (d[0] == 0 && d[1] == 0 && d[2] == 0)
      throw Error("--dir must not be the zero vector", ErrorKind::kUsage);
  }

  const PackedMesh mesh = load_space(space, !command.no_check, log);
  const Models models = choose_models(mesh, space.name(), request, log);
  const PointLocator locator(mesh);
  std::vector<RayStart> starts;
  std::vector<int> start_of(requests.size(), -1);  // index into starts, or -1 for outside/zero
  for (size_t n = 0; n < requests.size(); ++n) {
    const Vec3& d = requests[n].second;
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;  // reported as degenerate
    if (auto ray = chart_ray(mesh, locator, requests[n].first, d, "--dir", models.launch,
                             models.geodesics)) {
      start_of[n] = static_cast<int>(starts.size());
      starts.push_back(*ray);
      starts.back().max_length = max_length;
    } else if (!many) {
      // One ray from outside is bad input, as it is for path and render (exit 1); in a --rays
      // batch it is one line's answer ("outside") and the others still run.
      throw Error("--from " + command.from + " is outside the mesh (chart coordinates)");
    }
  }
  auto walker = make_walker(
      mesh, device, precision,
      [&log](const std::string& notice) { log << "spacetrace: " << notice << "\n"; },
      models.geodesics, request.layout);
  const auto objects = scene ? attach_objects(mesh, scene->objects, *walker, log) : nullptr;
  const std::vector<RayHit> hits = walker->walk(
      starts, command.max_steps, many ? progress_printer(log, "traced") : ProgressCallback{});
  for (size_t n = 0; n < requests.size(); ++n) {
    RayHit hit;
    if (start_of[n] >= 0) {
      hit = hits[start_of[n]];
    } else {
      const Vec3& d = requests[n].second;
      hit.status = (d[0] == 0 && d[1] == 0 && d[2] == 0) && locator.locate(requests[n].first)
                       ? RayStatus::kDegenerate
                       : RayStatus::kOutside;
      hit.base = -1;
    }
    if (command.json)
      out << ray_json(mesh, hit, objects.get()).dump() << "\n";
    else
      out << ray_text(mesh, hit, objects.get()) << "\n";
  }
}

void run_path(const PathCommand& command, std::ostream& log) {
  if (path_is_2d(command)) return run_path_2d(command, log);  // a 2D space-mesh (issue 16)
  if (!command.device.empty())
    throw Error("--device applies to path on a 2D space-mesh; a 3D path walks on the CPU",
                ErrorKind::kUsage);
  if (command.output.empty()) throw Error("path needs -o path.vtp", ErrorKind::kUsage);
  require_positive_steps(command.max_steps, "--max-steps");
  const double max_length = checked_max_length(command.max_length);
  const Vec3 from = parse_vec3(command.from, "--from");
  const Vec3 dir = parse_vec3(command.dir, "--dir");
  ModelRequest request = parse_models(command.geodesics, command.launch);
  std::optional<Scene> scene;
  if (!command.scene.empty()) scene = load_scene(command.scene);
  if (scene && !scene->objects.empty()) request.connection_refused = kObjectsRefused;
  const SpaceSource space = scene_space(command.mesh, scene ? &*scene : nullptr, "path");
  const PackedMesh mesh = load_space(space, !command.no_check, log);
  const Models models = choose_models(mesh, space.name(), request, log);
  const PointLocator locator(mesh);
  auto ray = chart_ray(mesh, locator, from, dir, "--dir", models.launch, models.geodesics);
  if (!ray) throw Error("--from " + command.from + " is outside the mesh (chart coordinates)");
  ray->max_length = max_length;
  const ObjectIndex objects =
      index_objects(mesh, scene ? scene->objects : std::vector<SceneObject>{});
  const TracedPath path = trace_path(mesh, *ray, command.max_steps, models.geodesics, &objects);
  GeodesicPolyline line;
  for (const PathPoint& p : path.points) {
    line.chart.push_back(chart_point(mesh, p.base, p.position));
    line.embedding.push_back(embedding_point(mesh, p.base, p.position));
    line.length.push_back(p.length);
  }
  write_path_vtp(line, command.output);
  log << "spacetrace: wrote " << command.output << ": " << line.chart.size() << " points, "
      << ray_status_name(path.hit.status) << ", length " << path.hit.length << "\n";
}

}  // namespace spacemesh::app
