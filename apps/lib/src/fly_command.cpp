// spacetrace fly and animate: camera moves through the tracer's navigation.
#include "spacemesh/app/fly_command.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/options.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/io/atomic_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/tracer/backends.h"
#include "spacemesh/tracer/camera.h"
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
                  "flat | smooth | smooth-unlifted (default: smooth where the mesh has vertex "
                  "normals, else flat)");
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
      "animate", "Render the frames of a straight geodesic flight along look into a directory");
  animate->add_option("MESH", command.mesh, "space-mesh: .bases or .vtu")->required();
  animate->add_option("--eye", command.eye, "start position X,Y,Z (chart)")->required();
  animate->add_option("--look", command.look, "flight and view direction (chart)")->required();
  animate->add_option("--up", command.up, "up direction (chart)")->capture_default_str();
  animate->add_option("--speed", command.speed, "R^4 length per second")->capture_default_str();
  animate->add_option("--duration", command.duration, "seconds")->capture_default_str();
  animate->add_option("--fps", command.fps, "frames per second")->capture_default_str();
  animate->add_option("--fov", command.fov_degrees, "horizontal field of view, degrees")
      ->capture_default_str();
  animate->add_option("--size", command.size, "frame size WxH")->capture_default_str();
  animate->add_option("-o,--output", command.output, "directory for frame_%04d.png")->required();
  animate
      ->add_option("--shade", command.shade,
                   "checker | position | boundary | depth | steps | texture:FILE")
      ->capture_default_str();
  animate->add_option("--device", command.device, "auto | cpu | opencl | opencl:P:D")
      ->capture_default_str();
  animate->add_option("--precision", command.precision,
                      "float | double (default: float on OpenCL, double on the CPU reference)");
  animate->add_option("--geodesics", command.geodesics,
                      "flat | smooth | smooth-unlifted (default: smooth where the mesh has vertex "
                      "normals, else flat)");
  animate->add_option("--launch", command.launch,
                      "affine | smooth (default: smooth where the mesh has vertex Jacobians)");
  animate->add_option("--max-steps", command.max_steps, "step cap per ray")->capture_default_str();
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
  const ModelRequest request = parse_models(command.geodesics, command.launch);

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

int run_animate(const AnimateCommand& command, std::ostream& log) {
  const ChartView view = parse_view(command.eye, command.look, command.up);
  for (const auto& [value, flag] :
       {std::pair{command.speed, "--speed"}, std::pair{command.duration, "--duration"},
        std::pair{command.fps, "--fps"}})
    require_finite(value, flag);
  if (!(command.fps > 0)) throw Error("--fps must be positive", ErrorKind::kUsage);
  if (!(command.duration > 0)) throw Error("--duration must be positive", ErrorKind::kUsage);
  const double frames_wanted = std::round(command.fps * command.duration);
  constexpr double kMaxFrames = 100000;
  if (!(frames_wanted >= 1 && frames_wanted <= kMaxFrames))
    throw Error("--fps x --duration must give 1.." + std::to_string(static_cast<int>(kMaxFrames)) +
                    " frames, got " + std::to_string(frames_wanted),
                ErrorKind::kUsage);
  const int frames = static_cast<int>(frames_wanted);
  require_positive_steps(command.max_steps, "--max-steps");
  const ImageSize size = parse_size(command.size, "--size");
  const ShadeChoice shade_choice = parse_shade(command.shade, "--shade");
  const DeviceSpec device =
      parse_flag("device", "--device", [&] { return parse_device_spec(command.device); });
  std::optional<Precision> precision;
  if (!command.precision.empty())
    precision =
        parse_flag("precision", "--precision", [&] { return parse_precision(command.precision); });
  const ModelRequest request = parse_models(command.geodesics, command.launch);
  if (command.output.empty()) throw Error("--output must name a directory", ErrorKind::kUsage);
  require_memory(frame_memory_bytes(size.width, size.height), default_memory_limit(),
                 "a " + command.size + " frame", "use a smaller --size");
  ShadeSpec shade;
  shade.kind = shade_choice.kind;
  if (shade.kind == ShadeKind::kTexture) shade.texture = read_image(shade_choice.texture_path);

  const PackedMesh mesh = load_checked_mesh(command.mesh, !command.no_check, log);
  const Models models = choose_models(mesh, command.mesh, request, log);
  const PointLocator locator(mesh);
  const NavigationState start = start_state(mesh, locator, view, models.launch);
  CameraSpec base;
  base.fov_degrees = command.fov_degrees;
  base.width = size.width;
  base.height = size.height;
  // Checked once up front (fov, size), so a bad value fails before any frame is written.
  try {
    (void)Camera(mesh, locator,
                 camera_spec(chart_view(mesh, start, models.launch), models.launch, base));
  } catch (const Error& e) {
    throw with_flag_names(e, {{"fov", "--fov"}, {"look", "--look"}, {"up", "--up"}});
  }

  // What the frames depend on: a rerun into the same directory resumes only the same flight.
  const fs::path dir(command.output);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(command.output + ": cannot create the output directory" +
                (ec ? " (" + ec.message() + ")" : std::string()));
  nlohmann::json manifest;
  manifest["mesh"] = fs::absolute(command.mesh).lexically_normal().string();
  manifest["eye"] = to_json(view.eye);
  manifest["look"] = to_json(view.look);
  manifest["up"] = to_json(view.up);
  manifest["speed"] = command.speed;
  manifest["fps"] = command.fps;
  manifest["frames"] = frames;
  manifest["fov"] = command.fov_degrees;
  manifest["size"] = command.size;
  manifest["shade"] = command.shade;
  manifest["geodesics"] = geodesic_model_name(models.geodesics);
  manifest["launch"] = launch_model_name(models.launch);
  manifest["max_steps"] = command.max_steps;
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

  const NavigationMesh nav(mesh, models.geodesics);
  auto walker = make_walker(
      mesh, device, precision,
      [&log](const std::string& notice) { log << "spacetrace: " << notice << "\n"; },
      models.geodesics);
  log << "spacetrace: animating " << frames << " frames of " << size.width << "x" << size.height
      << " on " << walker->description() << ", " << launch_model_name(models.launch) << " launch\n";
  int written = 0, resumed = 0;
  bool told_boundary = false;
  for (int k = 0; k < frames; ++k) {
    const fs::path path = dir / frame_name(k);
    // Frames are written atomically, so any frame already there is complete.
    if (fs::exists(path)) {
      ++resumed;
      continue;
    }
    // From the start every time, as `fly --forward k*V/N` would (a flight in pieces differs from
    // one flight by the smooth model's accuracy).
    FlightPlan plan;
    plan.forward = k * command.speed / command.fps;
    const Flight flight = fly(nav, start, plan);
    if (flight.status == MoveStatus::kMaxSteps || flight.status == MoveStatus::kDegenerate)
      throw Error("the flight stopped early (" + std::string(move_status_name(flight.status)) +
                  ") at frame " + std::to_string(k) + " in tet " +
                  std::to_string(flight.state.tet()));
    if (flight.status == MoveStatus::kBoundary && !told_boundary) {
      log << "spacetrace: the flight reaches the boundary after " << flight.distance << " (frame "
          << k << "); later frames look from there\n";
      told_boundary = true;
    }
    const Camera camera(
        mesh, locator,
        camera_spec(chart_view(mesh, flight.state, models.launch), models.launch, base));
    FrameOptions options;
    options.max_steps = command.max_steps;
    const std::vector<RayHit> hits = trace_frame(camera, *walker, options);
    write_png(shade_hits(mesh, hits, size.width, size.height, shade), path.string());
    ++written;
    log << "spacetrace: frame " << k + 1 << "/" << frames << "\n";
  }
  log << "spacetrace: wrote " << written << " frames to " << command.output;
  if (resumed) log << " (" << resumed << " were already there)";
  log << "\n";
  return kExitOk;
}

}  // namespace spacemesh::app
