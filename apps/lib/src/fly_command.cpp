// spacetrace fly and animate: camera moves through the tracer's navigation.
#include "spacemesh/app/fly_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

#include "scene_support.h"
#include "spacemesh/app/camera_path_file.h"
#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/options.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/camera_path.h"
#include "spacemesh/tracer/navigation.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"
#include "trace_support.h"

namespace spacemesh::app {

namespace {

namespace fs = std::filesystem;

void require_finite(double value, const std::string& flag) {
  if (!std::isfinite(value))
    throw Error(flag + " must be a finite number, got " + std::to_string(value), ErrorKind::kUsage);
}

const FlagNames kCameraFlags = {{"eye", "--eye"}, {"look", "--look"}, {"up", "--up"}};

NavigationState start_state(const PackedMesh& mesh, const PointLocator& locator,
                            const ChartView& view, LaunchModel launch) {
  try {
    return navigation_state(mesh, locator, view, launch);
  } catch (const Error& e) {
    throw with_flag_names(e, kCameraFlags);
  }
}

ChartView parse_view(const std::string& eye, const std::string& look, const std::string& up) {
  return {parse_vec3(eye, "--eye"), parse_vec3(look, "--look"), parse_vec3(up, "--up")};
}

// The moves of one fly command, in their order: turns, then forward, strafe, vertical.
struct FlightPlan {
  TurnOptions turns;
  double forward = 0, strafe = 0, vertical = 0;
  int32_t max_steps = kDefaultFlightSteps;
};
struct Flight {
  NavigationState state;
  MoveStatus status = MoveStatus::kOk;
  double distance = 0;
  int32_t crossings = 0;
  int32_t boundary_id = -1;
};

Flight fly(const NavigationMesh& nav, const NavigationState& start, const FlightPlan& plan) {
  Flight flight;
  flight.state = turn(nav.mesh(), start, plan.turns);
  const std::pair<MoveDirection, double> moves[] = {{MoveDirection::kForward, plan.forward},
                                                    {MoveDirection::kStrafe, plan.strafe},
                                                    {MoveDirection::kVertical, plan.vertical}};
  for (const auto& [direction, distance] : moves) {
    if (distance == 0) continue;
    MoveOptions options;
    options.distance = distance;
    options.direction = direction;
    options.max_steps = plan.max_steps;
    const MoveResult r = move(nav, flight.state, options);
    flight.state = r.state;
    flight.status = r.status;
    flight.distance += r.distance;
    flight.crossings += r.crossings;
    flight.boundary_id = r.boundary_id;
    if (r.status != MoveStatus::kOk) break;  // no tunnelling on with the next move either
  }
  return flight;
}

nlohmann::json to_json(const Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

std::string text(const Vec3& v) {
  std::ostringstream s;
  s.precision(10);
  s << v[0] << "," << v[1] << "," << v[2];
  return s.str();
}

std::string number_text(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string frame_name(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", k);
  return name;
}

}  // namespace

CLI::App* add_fly_subcommand(CLI::App& app, FlyCommand& command) {
  CLI::App* fly = app.add_subcommand(
      "fly",
      "Move a camera along geodesics and print where it ends (turns first, then --forward, "
      "--strafe, --vertical)");
  fly->add_option("MESH", command.mesh, "space-mesh: .bases or .vtu")->required();
  fly->add_option("--eye", command.eye, "camera position X,Y,Z (chart)")->required();
  fly->add_option("--look", command.look, "view direction DX,DY,DZ (chart)")->required();
  fly->add_option("--up", command.up, "up direction UX,UY,UZ (chart)")->capture_default_str();
  fly->add_option("--forward", command.forward, "distance along look (R^4 length; < 0 back)");
  fly->add_option("--strafe", command.strafe, "distance along right (< 0 left)");
  fly->add_option("--vertical", command.vertical, "distance along up (< 0 down)");
  fly->add_option("--yaw", command.yaw, "turn look towards right first, degrees");
  fly->add_option("--pitch", command.pitch, "then look towards up, degrees");
  fly->add_option("--roll", command.roll, "then up towards right, degrees");
  fly->add_option("--geodesics", command.geodesics,
                  "flat | smooth | smooth-unlifted | smooth-quadratic (default: smooth-quadratic "
                  "on a built-in space, else smooth where the mesh has vertex normals, else flat; "
                  "the connection, the default of render and ray on the hypercone, the "
                  "wormhole and blackhole-isotropic, does not fly yet)");
  fly->add_option("--launch", command.launch,
                  "affine | smooth: how chart vectors map to the frame (default: smooth where the "
                  "mesh has vertex Jacobians)");
  fly->add_option("--max-steps", command.max_steps, "tets visited at most per move")
      ->capture_default_str();
  fly->add_flag("--json", command.json, "print one JSON object");
  fly->add_flag("--no-check", command.no_check,
                "fly through a mesh that spacemesh's checks reject (by default it is refused)");
  return fly;
}

CLI::App* add_animate_subcommand(CLI::App& app, AnimateCommand& command) {
  CLI::App* animate = app.add_subcommand(
      "animate",
      "Render the frames of a geodesic flight along look, or of a camera path, into a directory");
  animate->add_option("MESH", command.mesh,
                      "space-mesh: .bases or .vtu (REQUIRED unless --scene names a space)");
  animate->add_option("--scene", command.scene,
                      "scene file (docs/scenes.md): its objects appear in the frames (its camera "
                      "and sky do not: the flight and --shade give them)");
  animate->add_option("--eye", command.eye, "start position X,Y,Z (chart)");
  animate->add_option("--look", command.look, "flight and view direction (chart)");
  animate->add_option("--path", command.path,
                      "camera path file (TOML keyframes or a flight, docs/camera_paths.md) "
                      "instead of --eye/--look/--speed/--duration/--fov");
  animate->add_option("--up", command.up, "up direction (chart)")->capture_default_str();
  animate->add_option("--speed", command.speed, "R^4 length per second")->capture_default_str();
  animate->add_option("--duration", command.duration, "seconds")->capture_default_str();
  animate->add_option("--fps", command.fps, "frames per second")->capture_default_str();
  animate->add_option("--fov", command.fov_degrees,
                      "field of view, degrees (default 60): the pinhole's horizontal (under 180), "
                      "the fisheye circle's (up to 360)");
  animate->add_option("--size", command.size, "frame size WxH")->capture_default_str();
  animate->add_option("-o,--output", command.output, "directory for frame_%04d.png")->required();
  animate->add_option("--video", command.video,
                      "also encode the frames into this .mp4 (needs ffmpeg on PATH)");
  animate->add_option("--shade", command.shade, kShadeHelp)->capture_default_str();
  add_view_options(animate, command.camera, command.samples, command.sky_rotate);
  animate->add_option("--device", command.device, "auto | cpu | opencl | opencl:P:D")
      ->capture_default_str();
  animate->add_option("--precision", command.precision,
                      "float | double (default: float on OpenCL, double on the CPU reference)");
  animate->add_option(
      "--geodesics", command.geodesics,
      "flat | smooth | smooth-unlifted | smooth-quadratic (default: smooth-quadratic "
      "on a built-in space, else smooth where the mesh has vertex normals, else flat)");
  animate->add_option("--launch", command.launch,
                      "affine | smooth (default: smooth where the mesh has vertex Jacobians)");
  animate->add_option("--max-steps", command.max_steps, "step cap per ray")->capture_default_str();
  animate->add_option("--max-length", command.max_length,
                      "end every ray at this geodesic length (0: no bound; closed spaces have no "
                      "boundary to reach)");
  animate->add_flag("--no-check", command.no_check,
                    "trace a mesh that spacemesh's checks reject (by default it is refused)");
  return animate;
}

int run_fly(const FlyCommand& command, std::ostream& out, std::ostream& log) {
  const ChartView view = parse_view(command.eye, command.look, command.up);
  FlightPlan plan;
  const std::pair<double, const char*> numbers[] = {
      {command.forward, "--forward"},   {command.strafe, "--strafe"},
      {command.vertical, "--vertical"}, {command.yaw, "--yaw"},
      {command.pitch, "--pitch"},       {command.roll, "--roll"}};
  for (const auto& [value, flag] : numbers) require_finite(value, flag);
  require_positive_steps(command.max_steps, "--max-steps");
  plan.turns = {command.yaw, command.pitch, command.roll};
  plan.forward = command.forward;
  plan.strafe = command.strafe;
  plan.vertical = command.vertical;
  plan.max_steps = command.max_steps;
  ModelRequest request = parse_models(command.geodesics, command.launch);
  request.connection_refused = kNavigationRefused;

  const PackedMesh mesh = load_checked_mesh(command.mesh, !command.no_check, log);
  const Models models = choose_models(mesh, command.mesh, request, log);
  const PointLocator locator(mesh);
  const NavigationState start = start_state(mesh, locator, view, models.launch);
  const NavigationMesh nav(mesh, models.geodesics);
  const Flight flight = fly(nav, start, plan);
  const ChartView end = chart_view(mesh, flight.state, models.launch);
  const char* status = move_status_name(flight.status);
  if (command.json) {
    nlohmann::json j;
    j["eye"] = to_json(end.eye);
    j["look"] = to_json(end.look);
    j["up"] = to_json(end.up);
    j["tet"] = flight.state.tet();
    j["distance"] = flight.distance;
    j["status"] = status;
    j["crossings"] = flight.crossings;
    j["boundary"] =
        flight.status == MoveStatus::kBoundary
            ? nlohmann::json(flight.boundary_id >= 0 && static_cast<size_t>(flight.boundary_id) <
                                                            mesh.boundary_names.size()
                                 ? mesh.boundary_names[flight.boundary_id]
                                 : std::to_string(flight.boundary_id))
            : nlohmann::json(nullptr);
    out << j.dump() << "\n";
  } else {
    out << "eye " << text(end.eye) << "  look " << text(end.look) << "  up " << text(end.up)
        << "  tet " << flight.state.tet() << "  distance " << flight.distance << "  " << status
        << "\n";
  }
  if (flight.status == MoveStatus::kMaxSteps || flight.status == MoveStatus::kDegenerate) {
    log << "spacetrace: fly: the flight stopped early (" << status << ") after " << flight.distance
        << " in tet " << flight.state.tet() << "\n";
    return kExitInvalidInput;
  }
  return kExitOk;
}

namespace {

// The cameras of an animation, frame by frame: the command line's straight flight, a path
// file's flight (straight, or turning in steps of one frame) or its keyframes.
class FrameCameras {
 public:
  FrameCameras(const NavigationMesh& nav, const PointLocator& locator, LaunchModel launch,
               const CameraPath& path, double fps)
      : nav_(nav), launch_(launch), path_(path), fps_(fps) {
    if (path_.flight) {
      start_ = start_state(nav.mesh(), locator, path_.flight->start, launch);
      current_.state = start_;
    }
  }

  // Frames are asked for in increasing order (a turning flight steps from the frame before).
  struct Frame {
    ChartView view;
    double fov_degrees = 60;
    std::optional<Flight> flight;  // for flights
  };
  Frame at(int k) {
    Frame frame;
    if (!path_.flight) {
      const double t = path_.keyframes.front().time + k / fps_;
      const CameraKeyframe key = keyframe_camera_at(path_.keyframes, t);
      frame.view = key.view;
      frame.fov_degrees = key.fov_degrees;
      return frame;
    }
    const GeodesicFlight& g = *path_.flight;
    frame.fov_degrees = g.fov_degrees;
    if (!g.turns()) {
      // From the start every time, as `fly --forward k*V/N` would (a flight in pieces differs
      // from one flight by the smooth model's accuracy).
      FlightPlan plan;
      plan.forward = k * g.speed / fps_;
      frame.flight = fly(nav_, start_, plan);
    } else {
      for (; stepped_ < k; ++stepped_) {
        FlightPlan plan;
        plan.turns = {g.rates.yaw_degrees / fps_, g.rates.pitch_degrees / fps_,
                      g.rates.roll_degrees / fps_};
        plan.forward = g.speed / fps_;
        const Flight step = fly(nav_, current_.state, plan);
        current_.state = step.state;
        current_.status = step.status;
        current_.distance += step.distance;
        current_.crossings += step.crossings;
        current_.boundary_id = step.boundary_id;
        if (step.status == MoveStatus::kMaxSteps || step.status == MoveStatus::kDegenerate) break;
      }
      frame.flight = current_;
    }
    frame.view = chart_view(nav_.mesh(), frame.flight->state, launch_);
    return frame;
  }

 private:
  const NavigationMesh& nav_;
  LaunchModel launch_;
  const CameraPath& path_;
  double fps_;
  NavigationState start_;
  Flight current_;  // a turning flight's last stepped frame
  int stepped_ = 0;
};

// The path the command describes: the file's, or the straight flight of --eye/--look/--speed.
CameraPath animation_path(const AnimateCommand& command) {
  if (!command.path.empty()) {
    if (!command.eye.empty() || !command.look.empty())
      throw Error("--path gives the cameras: leave out --eye and --look", ErrorKind::kUsage);
    if (command.fov_degrees)
      throw Error("--path gives the field of view: leave out --fov (or set fov in the file)",
                  ErrorKind::kUsage);
    return read_camera_path(command.path);
  }
  if (command.eye.empty() || command.look.empty())
    throw Error("animate needs --eye and --look (a straight flight) or --path FILE",
                ErrorKind::kUsage);
  for (const auto& [value, flag] :
       {std::pair{command.speed, "--speed"}, std::pair{command.duration, "--duration"}})
    require_finite(value, flag);
  if (!(command.duration > 0)) throw Error("--duration must be positive", ErrorKind::kUsage);
  GeodesicFlight flight;
  flight.start = parse_view(command.eye, command.look, command.up);
  flight.speed = command.speed;
  flight.duration = command.duration;
  flight.fov_degrees = command.fov_degrees.value_or(60);
  CameraPath path;
  path.flight = flight;
  return path;
}

// An executable's path through $PATH, or empty.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / name;
    if (access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate))
      return candidate.string();
  }
  return {};
}

// Runs a program with arguments (no shell) and returns its exit status, -1 if it could not run.
int run_program(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t child = -1;
  if (posix_spawn(&child, arguments[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    return -1;
  int status = 0;
  if (waitpid(child, &status, 0) != child) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Encodes the frames into an H.264 .mp4 through a temporary file, renamed when ffmpeg succeeds.
void encode_video(const std::string& ffmpeg, const fs::path& dir, double fps,
                  const std::string& video, std::ostream& log) {
  const std::string partial = video + ".partial";
  const int status = run_program({ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-framerate",
                                  number_text(fps), "-i", (dir / "frame_%04d.png").string(), "-c:v",
                                  "libx264", "-pix_fmt", "yuv420p",
                                  // yuv420p needs even sizes.
                                  "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4", partial});
  if (status != 0) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw Error(video + ": ffmpeg failed (exit " + std::to_string(status) +
                "); the frames are complete in " + dir.string());
  }
  std::error_code ec;
  fs::rename(partial, video, ec);
  if (ec) throw Error(video + ": cannot rename the encoded video (" + ec.message() + ")");
  log << "spacetrace: wrote " << video << "\n";
}

}  // namespace

int run_animate(const AnimateCommand& command, std::ostream& log) {
  const CameraPath path = animation_path(command);
  require_finite(command.fps, "--fps");
  if (!(command.fps > 0)) throw Error("--fps must be positive", ErrorKind::kUsage);
  // A straight flight shows N*T frames (frame k at k/N s, the CLI's contract); keyframes show
  // their last keyframe too.
  const double frames_wanted = std::round(command.fps * path.duration()) + (path.flight ? 0 : 1);
  constexpr double kMaxFrames = 100000;
  if (!(frames_wanted >= 1 && frames_wanted <= kMaxFrames))
    throw Error("--fps x duration must give 1.." + std::to_string(static_cast<int>(kMaxFrames)) +
                    " frames, got " + std::to_string(frames_wanted),
                ErrorKind::kUsage);
  const int frames = static_cast<int>(frames_wanted);
  require_positive_steps(command.max_steps, "--max-steps");
  const double max_length = checked_max_length(command.max_length);
  const ImageSize size = parse_size(command.size, "--size");
  const ShadeChoice shade_choice = parse_shade(command.shade, "--shade");
  const DeviceSpec device =
      parse_flag("device", "--device", [&] { return parse_device_spec(command.device); });
  std::optional<Precision> precision;
  if (!command.precision.empty())
    precision =
        parse_flag("precision", "--precision", [&] { return parse_precision(command.precision); });
  ModelRequest request = parse_models(command.geodesics, command.launch);
  request.connection_refused = kNavigationRefused;
  if (command.output.empty()) throw Error("--output must name a directory", ErrorKind::kUsage);
  std::string ffmpeg;
  if (!command.video.empty()) {
    ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty())
      throw Error("--video " + command.video +
                  ": ffmpeg is not on PATH (on Debian: apt-get install ffmpeg); the frames alone "
                  "need no --video");
  }
  // The command line's fov is checked here; a camera path's with its first frame below.
  const Projection projection =
      parse_camera(command.camera, path.flight && command.path.empty() ? path.flight->fov_degrees
                                                                       : std::optional<double>());
  const int samples = checked_samples(command.samples);
  const std::array<double, 3> sky_rotation = parse_sky_rotate(command.sky_rotate, shade_choice);
  require_memory(frame_memory_bytes(size.width, size.height, 0, samples), default_memory_limit(),
                 "a " + command.size + " frame" +
                     (samples > 1 ? " of " + std::to_string(samples) + " samples a pixel" : ""),
                 samples > 1 ? "use a smaller --size or fewer --samples" : "use a smaller --size");
  ReadShade read = read_shade(shade_choice, sky_rotation);

  // The scene (read before the mesh, so a bad file fails fast) gives the objects, and the space
  // when no MESH is given.
  std::optional<Scene> scene;
  if (!command.scene.empty()) scene = load_scene(command.scene);
  const SpaceSource space = scene_space(command.mesh, scene ? &*scene : nullptr, "animate");
  const PackedMesh mesh = load_space(space, !command.no_check, log);
  ShadeSpec shade = attach_textures(std::move(read), mesh, space.name());
  const Models models = choose_models(mesh, space.name(), request, log);
  const PointLocator locator(mesh);
  const NavigationMesh nav(mesh, models.geodesics);
  FrameCameras cameras(nav, locator, models.launch, path, command.fps);
  CameraSpec base;
  base.width = size.width;
  base.height = size.height;
  base.projection = projection;
  auto frame_camera = [&](const FrameCameras::Frame& frame, int k) {
    CameraSpec spec = camera_spec(frame.view, models.launch, base);
    spec.fov_degrees = frame.fov_degrees;
    try {
      return Camera(mesh, locator, spec);
    } catch (const Error& e) {
      const std::string flags = path.flight && command.path.empty() ? "" : " (the camera path's)";
      throw Error(
          "frame " + std::to_string(k) + flags + ": " +
              with_flag_names(e, {{"fov", "--fov"}, {"look", "--look"}, {"up", "--up"}}).what(),
          e.kind());
    }
  };
  // Checked once up front (fov, size, the first camera), so a bad value fails before any frame.
  (void)frame_camera(cameras.at(0), 0);

  // What the frames depend on: a rerun into the same directory resumes only the same flight.
  const fs::path dir(command.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(command.output + ": cannot create the output directory" +
                (ec ? " (" + ec.message() + ")" : std::string()));
  nlohmann::json manifest;
  manifest["mesh"] = fs::absolute(space.name()).lexically_normal().string();
  // Only with a scene, so that directories written before --scene still resume.
  if (scene) manifest["scene"] = fs::absolute(command.scene).lexically_normal().string();
  if (command.path.empty()) {
    const GeodesicFlight& g = *path.flight;
    manifest["eye"] = to_json(g.start.eye);
    manifest["look"] = to_json(g.start.look);
    manifest["up"] = to_json(g.start.up);
    manifest["speed"] = g.speed;
    manifest["fov"] = g.fov_degrees;
  } else {
    manifest["path"] = camera_path_toml(path);
  }
  manifest["fps"] = command.fps;
  manifest["frames"] = frames;
  manifest["size"] = command.size;
  manifest["shade"] = command.shade;
  manifest["geodesics"] = geodesic_model_name(models.geodesics);
  manifest["launch"] = launch_model_name(models.launch);
  manifest["max_steps"] = command.max_steps;
  if (command.max_length > 0) manifest["max_length"] = command.max_length;
  // Only when not the default, so that directories written before these options still resume.
  if (projection != Projection::kPinhole) manifest["camera"] = projection_name(projection);
  if (samples > 1) manifest["samples"] = samples;
  if (!command.sky_rotate.empty())
    manifest["sky_rotate"] = {sky_rotation[0], sky_rotation[1], sky_rotation[2]};
  const fs::path manifest_path = dir / "flight.json";
  if (fs::exists(manifest_path)) {
    std::ifstream in(manifest_path);
    nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
    if (old.is_discarded() || old != manifest)
      throw Error(manifest_path.string() +
                  " describes another flight (or is unreadable): its frames would not resume "
                  "this one; use another --output directory or empty this one");
  } else {
    write_file_atomically(manifest_path.string(), manifest.dump(2) + "\n");
  }

  auto walker = make_walker(
      mesh, device, precision,
      [&log](const std::string& notice) { log << "spacetrace: " << notice << "\n"; },
      models.geodesics);
  const auto objects = scene ? attach_objects(mesh, scene->objects, *walker, log) : nullptr;
  shade.objects = objects.get();
  log << "spacetrace: animating " << frames << " frames of " << size.width << "x" << size.height
      << " on " << walker->description() << ", " << launch_model_name(models.launch) << " launch\n";
  int written = 0, resumed = 0;
  bool told_boundary = false;
  for (int k = 0; k < frames; ++k) {
    const fs::path frame_path = dir / frame_name(k);
    // Frames are written atomically, so any frame already there is complete. A turning flight
    // still steps through the skipped frames (cameras.at steps from the frame before).
    if (fs::exists(frame_path)) {
      ++resumed;
      continue;
    }
    const FrameCameras::Frame frame = cameras.at(k);
    if (frame.flight) {
      const Flight& flight = *frame.flight;
      if (flight.status == MoveStatus::kMaxSteps || flight.status == MoveStatus::kDegenerate)
        throw Error("the flight stopped early (" + std::string(move_status_name(flight.status)) +
                    ") at frame " + std::to_string(k) + " in tet " +
                    std::to_string(flight.state.tet()));
      if (flight.status == MoveStatus::kBoundary && !told_boundary) {
        log << "spacetrace: the flight reaches the boundary after " << flight.distance << " (frame "
            << k << "); later frames look from there\n";
        told_boundary = true;
      }
    }
    const Camera camera = frame_camera(frame, k);
    FrameOptions options;
    options.max_steps = command.max_steps;
    options.max_length = max_length;
    options.samples = samples;
    const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
    write_png(shade_samples(mesh, hits, size.width, size.height, samples, shade),
              frame_path.string());
    ++written;
    log << "spacetrace: frame " << k + 1 << "/" << frames << "\n";
  }
  log << "spacetrace: wrote " << written << " frames to " << command.output;
  if (resumed) log << " (" << resumed << " were already there)";
  log << "\n";
  if (!command.video.empty()) encode_video(ffmpeg, dir, command.fps, command.video, log);
  return kExitOk;
}

}  // namespace spacemesh::app
