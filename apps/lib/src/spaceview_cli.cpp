// spaceview's options and setup (see spacemesh/app/spaceview_cli.h).
#include "spacemesh/app/spaceview_cli.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "scene_support.h"
#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/options.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/limits.h"
#include "trace_support.h"

namespace spacemesh::app {

namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<double> parse_scales(const std::string& text) {
  std::vector<double> scales;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(value > 0 && value <= 1))
      throw Error(
          "--benchmark-scales must be numbers in (0, 1] separated by commas, got '" + text + "'",
          ErrorKind::kUsage);
    scales.push_back(value);
  }
  if (scales.empty()) throw Error("--benchmark-scales is empty", ErrorKind::kUsage);
  return scales;
}

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the " + what);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void add_spaceview_options(CLI::App& app, SpaceviewCommand& c) {
  app.add_option("MESH", c.mesh,
                 "space-mesh (.vtu, .bases) or spec file (.toml); REQUIRED unless --scene names "
                 "a space");
  app.add_option("--scene", c.scene,
                 "scene file (TOML, docs/scenes.md): its objects are drawn; its space, camera "
                 "and sky are used where the command line gives none");
  app.add_option("--eye", c.eye, "camera position X,Y,Z (chart; default: the space's view)");
  app.add_option("--look", c.look, "view direction DX,DY,DZ (chart)");
  app.add_option("--up", c.up, "up direction (chart)")->capture_default_str();
  app.add_option("--fov", c.fov_degrees, "horizontal field of view, degrees (default 60)");
  app.add_option("--size", c.size, "full view size WxH")->capture_default_str();
  app.add_option("--shade", c.shade, "checker | position | boundary | depth | steps")
      ->capture_default_str();
  app.add_option("--device", c.device, "auto | cpu | opencl | opencl:P:D")->capture_default_str();
  app.add_option("--precision", c.precision, "float | double");
  app.add_option("--geodesics", c.geodesics,
                 "flat | smooth | smooth-unlifted | smooth-quadratic (default: smooth-quadratic "
                 "on a built-in space, else smooth where the mesh has normals, else flat; the "
                 "connection, spacetrace's default on the hypercone, the wormhole and "
                 "blackhole-isotropic, does not "
                 "fly yet)");
  app.add_option("--launch", c.launch, "affine | smooth (default: smooth with Jacobians)");
  app.add_option("--speed", c.speed, "top speed, R^4 length per second (default: size/8)");
  app.add_option("--scale", c.scale, "resolution scale of the refined view, (0,1]")
      ->capture_default_str();
  app.add_option("--preview-scale", c.preview_scale,
                 "resolution of the preview while moving, relative to the refined view")
      ->capture_default_str();
  app.add_option("--samples", c.samples,
                 "rays per pixel of the refined (still) view, on spacetrace render's stratified "
                 "grid (4 = 2x2), averaged in linear light; the preview while moving takes one; "
                 "1.." +
                     std::to_string(kMaxSamples))
      ->capture_default_str();
  app.add_option("--max-steps", c.max_steps, "step cap per ray")->capture_default_str();
  app.add_option("--max-length", c.max_length,
                 "end every ray at this geodesic length (0: no bound; closed spaces have no "
                 "boundary to reach)")
      ->capture_default_str();
  app.add_option("--script", c.script, "play scripted input from FILE, then exit");
  app.add_option("--script-timeout", c.script_timeout, "seconds one wait-refined may take")
      ->capture_default_str();
  app.add_flag("--benchmark", c.benchmark,
               "render frames per resolution scale without a window and print frames/s (JSON)");
  app.add_option("--benchmark-frames", c.benchmark_frames, "frames per scale")
      ->capture_default_str();
  app.add_option("--benchmark-scales", c.benchmark_scales, "resolution scales, comma-separated")
      ->capture_default_str();
  app.add_flag("--no-check", c.no_check, "view a mesh that spacemesh's checks reject");
  // What the command line gave, so that a scene file fills in only the rest.
  app.callback([&app, &c] {
    for (const CLI::Option* option : app.get_options())
      if (option->count() > 0) c.given.insert(option->get_name());
  });
}

std::string no_display_message(const std::string& detail) {
  return "cannot open a window (" + detail +
         "). spaceview needs a display; without one run it under a virtual X server, e.g. "
         "`xvfb-run -a -s \"-screen 0 1280x800x24\" spaceview ...` (package xvfb), or use "
         "--benchmark to time it headless";
}

namespace {

std::string vec3_option(const Vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v[0], v[1], v[2]);
  return text;
}

// Fills the command's space, camera and sky from the scene wherever the command line gave none
// (as spacetrace render --scene does); the file's bad values are named by file and key.
void apply_scene_to_spaceview(const Scene& scene, SpaceviewCommand& c, std::ostream& log) {
  auto unset = [&](const char* name) { return c.given.count(name) == 0; };
  if (unset("MESH")) c.mesh = scene_space("", &scene, "spaceview").name();
  if (scene.eye && unset("--eye")) c.eye = vec3_option(*scene.eye);
  if (scene.look && unset("--look")) c.look = vec3_option(*scene.look);
  if (scene.up && unset("--up")) c.up = vec3_option(*scene.up);
  if (scene.fov_degrees && unset("--fov")) {
    const double fov = *scene.fov_degrees;
    if (!(fov > 0 && fov < 180))
      throw Error(scene.source +
                      ": camera: key 'fov': spaceview's pinhole camera needs a fov between 0 and "
                      "180 degrees (exclusive), got " +
                      std::to_string(fov),
                  ErrorKind::kInvalidInput);
    c.fov_degrees = fov;
  }
  if (scene.width && scene.height && unset("--size"))
    c.size = std::to_string(*scene.width) + "x" + std::to_string(*scene.height);
  if (scene.shade && unset("--shade")) {
    ShadeChoice shade;
    try {
      shade = parse_shade(*scene.shade, scene.source + ": sky: key 'shade':");
    } catch (const Error& e) {
      throw Error(e.what(), ErrorKind::kInvalidInput);
    }
    if (shade.kind == ShadeKind::kTexture)
      log << "spaceview: " << scene.source
          << ": the sky's texture is not drawn by spaceview (spacetrace render draws it); the "
             "checker is shown instead\n";
    else
      c.shade = *scene.shade;
  }
}

}  // namespace

SpaceviewSetup prepare_spaceview(const SpaceviewCommand& command, std::ostream& log) {
  // The scene first: its errors come before any mesh is loaded, and it may name the space.
  SpaceviewCommand c = command;
  std::optional<Scene> scene;
  if (!c.scene.empty()) {
    scene = load_scene(c.scene);
    apply_scene_to_spaceview(*scene, c, log);
  }
  if (c.mesh.empty())
    throw Error("spaceview needs MESH, or --scene FILE whose [space] names a mesh or a spec",
                ErrorKind::kUsage);
  std::vector<SceneObject> objects;
  if (scene) objects = scene->objects;
  SpaceviewSetup setup;
  viewer::ViewSettings& s = setup.settings;
  const ImageSize size = parse_size(c.size, "--size");
  s.width = size.width;
  s.height = size.height;
  s.samples = checked_samples(c.samples);
  require_memory(
      frame_memory_bytes(size.width, size.height, 0, s.samples), default_memory_limit(),
      "a " + c.size + " view" +
          (s.samples > 1 ? " of " + std::to_string(s.samples) + " samples a pixel" : ""),
      s.samples > 1 ? "use a smaller --size or fewer --samples" : "use a smaller --size");
  if (!(c.scale > 0 && c.scale <= 1))
    throw Error("--scale must be in (0, 1], got " + std::to_string(c.scale), ErrorKind::kUsage);
  if (!(c.preview_scale > 0 && c.preview_scale <= 1))
    throw Error("--preview-scale must be in (0, 1], got " + std::to_string(c.preview_scale),
                ErrorKind::kUsage);
  if (!(c.speed >= 0) || !std::isfinite(c.speed))
    throw Error("--speed must be positive, got " + std::to_string(c.speed), ErrorKind::kUsage);
  require_positive_steps(c.max_steps, "--max-steps");
  s.scale = c.scale;
  s.preview_scale = c.preview_scale;
  s.max_steps = c.max_steps;
  s.max_length = checked_max_length(c.max_length);
  const ShadeChoice shade = parse_shade(c.shade, "--shade");
  if (shade.kind == ShadeKind::kTexture)
    throw Error("--shade texture is not offered by spaceview (use spacetrace render)",
                ErrorKind::kUsage);
  s.shade.kind = shade.kind;
  s.shade_name = c.shade;
  s.device = parse_flag("device", "--device", [&] { return parse_device_spec(c.device); });
  if (!c.precision.empty())
    s.precision =
        parse_flag("precision", "--precision", [&] { return parse_precision(c.precision); });
  ModelRequest request = parse_models(c.geodesics, c.launch);
  request.connection_refused = kNavigationRefused;
  if (c.eye.empty() != c.look.empty())
    throw Error("--eye and --look go together", ErrorKind::kUsage);
  if (!c.script.empty())
    setup.script = viewer::parse_script(read_text(c.script, "script"), c.script, kScriptTimeStep);

  // The mesh, and the spec it came from (which makes its parameters editable).
  if (ends_with(c.mesh, ".toml")) {
    const SpaceSpec spec = parse_spec_file(c.mesh);
    log << "spaceview: generating " << spec.space << " from " << c.mesh << "\n";
    setup.space = viewer::generate_space_for_viewer(spec, c.mesh, std::move(objects));
  } else {
    PackedMesh mesh = load_checked_mesh(c.mesh, !c.no_check, log);
    std::optional<SpaceSpec> spec;
    if (ends_with(c.mesh, ".vtu")) {
      const std::string stored = read_vtu(c.mesh).metadata.spec_toml;
      if (!stored.empty()) {
        try {
          spec = parse_spec_text(stored, c.mesh + " (stored spec)");
        } catch (const Error& e) {
          log << "spaceview: the stored spec cannot be re-meshed (" << e.what()
              << "); its parameters are not editable\n";
        }
      }
    }
    setup.space =
        std::make_shared<const viewer::Space>(std::move(mesh), spec, c.mesh, std::move(objects));
  }
  if (setup.space->objects())
    report_objects(setup.space->mesh(), *setup.space->objects(), log, "spaceview");
  const PackedMesh& mesh = setup.space->mesh();
  const Models models = choose_models(mesh, c.mesh, request, log);
  s.geodesics = models.geodesics;
  s.launch = models.launch;

  // The start camera: as given, else the space's own view point.
  double fov = 60;
  if (!c.eye.empty()) {
    setup.start = {parse_vec3(c.eye, "--eye"), parse_vec3(c.look, "--look"),
                   parse_vec3(c.up, "--up")};
  } else {
    std::optional<ViewPoint> view;
    try {
      if (!mesh.space.empty()) view = space_info(mesh.space).view;
    } catch (const Error&) {
    }
    if (!view)
      throw Error("--eye and --look are needed: " + c.mesh + " has no default view point" +
                      (mesh.space.empty() ? "" : " (space " + mesh.space + ")"),
                  ErrorKind::kUsage);
    setup.start = {view->eye, view->look, view->up};
    fov = view->fov_degrees;
  }
  s.fov_degrees = c.fov_degrees > 0 ? c.fov_degrees : fov;
  setup.motion.max_speed = c.speed > 0 ? c.speed : setup.space->size() / 8;
  // The start camera and the view are checked here, so that their errors name the flags.
  try {
    const NavigationState state =
        navigation_state(mesh, setup.space->locator(), setup.start, s.launch);
    CameraSpec spec;
    spec.fov_degrees = s.fov_degrees;
    spec.width = s.width;
    spec.height = s.height;
    (void)Camera(mesh, setup.space->locator(),
                 camera_spec(chart_view(mesh, state, s.launch), s.launch, spec));
  } catch (const Error& e) {
    throw with_flag_names(e,
                          {{"eye", "--eye"}, {"look", "--look"}, {"up", "--up"}, {"fov", "--fov"}});
  }
  return setup;
}

int run_spaceview_benchmark(const SpaceviewCommand& c, const SpaceviewSetup& setup,
                            std::ostream& out, std::ostream& log) {
  if (c.benchmark_frames < 1)
    throw Error("--benchmark-frames must be at least 1", ErrorKind::kUsage);
  const std::vector<double> scales = parse_scales(c.benchmark_scales);
  // The viewer constructs the start state and camera exactly as the window would.
  viewer::Viewer view(setup.space, setup.settings, setup.start, setup.motion);
  auto walker = make_walker(
      setup.space->mesh(), setup.settings.device, setup.settings.precision,
      [&log](const std::string& notice) { log << "spaceview: " << notice << "\n"; },
      setup.settings.geodesics);
  viewer::attach_space_objects(*setup.space, *walker);
  nlohmann::json j;
  j["mesh"] = c.mesh;
  j["tets"] = setup.space->mesh().tet_count();
  j["walker"] = walker->description();
  j["geodesics"] = geodesic_model_name(setup.settings.geodesics);
  j["size"] = c.size;
  j["frames"] = c.benchmark_frames;
  j["samples"] = setup.settings.samples;
  j["scales"] = nlohmann::json::array();
  for (double scale : scales) {
    const CameraSpec camera = view.camera_spec_at(scale);
    // One frame first, so that kernel compilation and the mesh upload are not timed.
    (void)viewer::render_view(*setup.space, camera, *walker, setup.settings.shade,
                              setup.settings.max_steps, setup.settings.max_length,
                              setup.settings.samples);
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < c.benchmark_frames; ++k)
      (void)viewer::render_view(*setup.space, camera, *walker, setup.settings.shade,
                                setup.settings.max_steps, setup.settings.max_length,
                                setup.settings.samples);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json row;
    row["scale"] = scale;
    row["width"] = camera.width;
    row["height"] = camera.height;
    row["seconds_per_frame"] = seconds / c.benchmark_frames;
    row["frames_per_second"] = c.benchmark_frames / seconds;
    j["scales"].push_back(row);
    log << "spaceview: scale " << scale << " (" << camera.width << "x" << camera.height
        << "): " << c.benchmark_frames / seconds << " frames/s\n";
  }
  out << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace spacemesh::app
