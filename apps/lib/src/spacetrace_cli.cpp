#include "spacemesh/app/spacetrace_cli.h"

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "bench_options.h"
#include "scene_export_command.h"
#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/fly_command.h"
#include "spacemesh/app/trace_2d_commands.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/bench/bench_cli.h"
#include "trace_support.h"

namespace spacemesh::app {

namespace {

constexpr const char* kPhysicsNote =
    "Rays are geodesics of a spatial slice (a Riemannian 3-space embedded in R^4), walked tet by "
    "tet in barycentric coordinates; they are not light in spacetime (no time, no redshift).";

void add_device_options(CLI::App* command, std::string& device, std::string& precision) {
  command->add_option("--device", device, "auto | cpu | opencl | opencl:P:D (platform:device)")
      ->capture_default_str();
  command->add_option("--precision", precision,
                      "float | double (default: float on OpenCL, double on the CPU reference)");
}

void add_layout_option(CLI::App* command, std::string& layout) {
  command->add_option("--layout", layout,
                      "bases | compact: how the walker (CPU or OpenCL) holds the mesh (compact: "
                      "one record per tet, flat geodesics only; default bases)");
}

void add_check_option(CLI::App* command, bool& no_check) {
  command->add_flag("--no-check", no_check,
                    "trace a mesh that spacemesh's checks reject (by default it is refused)");
}

void add_model_options(CLI::App* command, std::string& geodesics, std::string& launch) {
  command->add_option(
      "--geodesics", geodesics,
      "flat | smooth | smooth-unlifted | smooth-quadratic (needs a built-in "
      "space) | connection (the chart's metric and Christoffel symbols "
      "interpolated, RK4 in each tet; needs the chart metric, which a metric "
      "mesh carries or its named space gives; no objects; affine launch only) "
      "(default: connection on the hypercone, the wormhole and blackhole-isotropic and on a metric "
      "mesh it can walk, smooth-quadratic on another built-in space, else smooth "
      "where the mesh has vertex normals, else flat; where the connection would "
      "be the default but the command has objects or --launch smooth, "
      "smooth-quadratic, or flat on a metric mesh; a notice says why whenever "
      "it falls back; a 2D space-mesh takes flat | smooth, default smooth)");
  command->add_option("--launch", launch,
                      "affine | smooth (default: affine for the connection model, else smooth "
                      "where the mesh has vertex Jacobians)");
}

struct SpacetraceCommands {
  RenderCommand render;
  RayCommand ray;
  PathCommand path;
  FlyCommand fly;
  AnimateCommand animate;
  bench::BenchCommand bench;
  bench::FidelityCommand fidelity;
  bench::FigureCommand figure;
  bench::ClosedFormCommand closed_forms;
  FanCommand fan;  // 2D spaces only
  SceneExportCommand scene_export;
};

struct SpacetraceApps {
  CLI::App* render = nullptr;
  CLI::App* ray = nullptr;
  CLI::App* path = nullptr;
  CLI::App* fly = nullptr;
  CLI::App* animate = nullptr;
  CLI::App* fan = nullptr;
  CLI::App* scene_export = nullptr;
  BenchApps bench;
};

// Declares the subcommands on `app`, writing what is given into `commands`.
SpacetraceApps add_spacetrace_options(CLI::App& app, SpacetraceCommands& commands) {
  app.description(std::string("spacetrace: render what an observer inside a space-mesh sees.\n") +
                  kPhysicsNote);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("spacetrace ") + SPACEMESH_VERSION_STRING);
  SpacetraceApps apps;
  RenderCommand& render = commands.render;
  apps.render = app.add_subcommand(
      "render", "Render what the camera sees from inside the mesh (pinhole, panorama or fisheye)");
  // MESH, --eye and --look may come from --scene instead; render_options says when none does.
  apps.render->add_option(
      "MESH", render.mesh,
      "space-mesh: .bases or .vtu, 3D or 2D (REQUIRED unless --scene names a space)");
  apps.render->add_option("--eye", render.eye,
                          "camera position X,Y,Z (chart; REQUIRED unless given by --scene)");
  apps.render->add_option("--look", render.look,
                          "view direction DX,DY,DZ (chart; REQUIRED unless given by --scene)");
  apps.render->add_option("--scene", render.scene,
                          "scene file (TOML, docs/scenes.md): space, camera, sky and objects; "
                          "the command line overrides it");
  apps.render->add_option("--up", render.up, "up direction UX,UY,UZ (chart)")
      ->capture_default_str();
  apps.render
      ->add_option("--fov", render.fov_degrees,
                   "field of view, degrees: the pinhole's horizontal (under 180), the fisheye "
                   "circle's (up to 360)")
      ->capture_default_str();
  apps.render->add_option("--size", render.size, "image size WxH")->capture_default_str();
  apps.render->add_option("-o,--output", render.output, "output PNG")->required();
  apps.render->add_option("--shade", render.shade, kShadeHelp)->capture_default_str();
  add_view_options(apps.render, render.camera, render.samples, render.sky_rotate);
  apps.render->add_option("--hits", render.hits,
                          "also write per-pixel floats (OpenEXR; with --samples, of each pixel's "
                          "centre ray)");
  apps.render->add_option("--max-memory", render.max_memory,
                          "refuse frames needing more (e.g. 4G; default $SPACEMESH_MAX_MEMORY, "
                          "else half the RAM)");
  apps.render->add_option("--max-length", render.max_length,
                          "end every ray at this geodesic length (status 'length'; for closed "
                          "spaces)");
  apps.render->add_option("--max-steps", render.max_steps, "step cap per ray")
      ->capture_default_str();
  add_device_options(apps.render, render.device, render.precision);
  add_model_options(apps.render, render.geodesics, render.launch);
  add_layout_option(apps.render, render.layout);
  add_check_option(apps.render, render.no_check);

  RayCommand& ray = commands.ray;
  apps.ray = app.add_subcommand("ray", "Trace single rays and report where they end");
  apps.ray->add_option(
      "MESH", ray.mesh,
      "space-mesh: .bases or .vtu, 3D or 2D (REQUIRED unless --scene names a space)");
  apps.ray->add_option("--scene", ray.scene,
                       "scene file (docs/scenes.md): rays end on its objects ('object' status)");
  // One ray (--from and --dir, both required) or a file of them (--rays): CLI11 cannot mark an
  // option required-unless-another, so the pairing is declared and said in the help.
  CLI::Option* from =
      apps.ray->add_option("--from", ray.from, "REQUIRED (unless --rays): start X,Y,Z (chart)");
  CLI::Option* dir = apps.ray->add_option(
      "--dir", ray.dir, "REQUIRED (unless --rays): direction DX,DY,DZ (chart vector at the start)");
  from->needs(dir);
  dir->needs(from);
  apps.ray
      ->add_option("--rays", ray.rays_file,
                   "file of 'x y z dx dy dz' lines: one answer per line, in order (plain text, "
                   "or JSON with --json)")
      ->excludes(from)
      ->excludes(dir);
  apps.ray->add_flag("--json", ray.json, "one JSON object per ray");
  apps.ray->add_option("--max-steps", ray.max_steps, "step cap per ray")->capture_default_str();
  apps.ray->add_option("--max-length", ray.max_length,
                       "end the ray at this geodesic length (status 'length', hit.chart the end "
                       "point)");
  ray.device = "cpu";
  add_device_options(apps.ray, ray.device, ray.precision);
  add_model_options(apps.ray, ray.geodesics, ray.launch);
  add_layout_option(apps.ray, ray.layout);
  add_check_option(apps.ray, ray.no_check);

  PathCommand& path = commands.path;
  apps.path = app.add_subcommand("path", "Write one geodesic as a VTK polyline (.vtp)");
  apps.path->add_option(
      "MESH", path.mesh,
      "space-mesh: .bases or .vtu, 3D or 2D (REQUIRED unless --scene names a space)");
  apps.path->add_option("--scene", path.scene,
                        "scene file (docs/scenes.md): the path ends on the first object it meets");
  apps.path->add_option("--from", path.from, "start X,Y,Z (chart)")->required();
  apps.path->add_option("--dir", path.dir, "direction DX,DY,DZ (chart)")->required();
  apps.path->add_option("-o,--output", path.output, "output .vtp")->required();
  apps.path->add_option("--max-steps", path.max_steps, "step cap")->capture_default_str();
  apps.path->add_option("--max-length", path.max_length, "end the path at this geodesic length");
  add_model_options(apps.path, path.geodesics, path.launch);
  apps.path->add_option("--device", path.device,
                        "2D space-mesh only: cpu (default) | opencl | opencl:P:D | auto");
  add_check_option(apps.path, path.no_check);

  FanCommand& fan = commands.fan;
  apps.fan = app.add_subcommand(
      "fan", "2D spaces: write a fan of geodesics as polylines on the surface in R^3 (.vtp)");
  apps.fan
      ->add_option("MESH", fan.mesh,
                   "2D space-mesh: .vtu or 2D .bases (spacemesh generate --dim 2)")
      ->required();
  apps.fan->add_option("--from", fan.from, "start X,Y (chart; X,Y,Z on an imported surface)")
      ->required();
  apps.fan
      ->add_option("--dir", fan.dir,
                   "central direction DX,DY (chart; DX,DY,DZ on an imported surface)")
      ->required();
  apps.fan->add_option("--spread", fan.spread_deg, "total opening, degrees on the surface")
      ->capture_default_str();
  apps.fan->add_option("--count", fan.count, "number of geodesics")->capture_default_str();
  apps.fan->add_option("-o,--output", fan.output, "output .vtp")->required();
  apps.fan->add_option("--max-steps", fan.max_steps, "step cap per ray")->capture_default_str();
  apps.fan->add_option("--max-length", fan.max_length, "end every ray at this geodesic length");
  apps.fan->add_option(
      "--geodesics", fan.geodesics,
      "flat | smooth (default: smooth; normals estimated where the mesh has none)");
  apps.fan->add_option("--device", fan.device, "cpu (default) | opencl | opencl:P:D | auto");

  apps.scene_export = add_scene_export_subcommand(app, commands.scene_export);

  apps.fly = add_fly_subcommand(app, commands.fly);
  apps.animate = add_animate_subcommand(app, commands.animate);

  apps.bench = add_bench_subcommands(app, commands.bench, commands.fidelity, commands.figure,
                                     commands.closed_forms);
  for (CLI::App* command :
       {apps.render, apps.ray, apps.path, apps.fly, apps.animate, apps.bench.bench})
    command->footer(kPhysicsNote);
  return apps;
}

}  // namespace

struct SpacetraceCli::Parser {
  CLI::App app;
  SpacetraceCommands commands;
  SpacetraceApps apps = add_spacetrace_options(app, commands);
};

SpacetraceCli::SpacetraceCli() : parser_(std::make_unique<Parser>()) {}
SpacetraceCli::~SpacetraceCli() = default;

std::optional<int> SpacetraceCli::parse(int argc, char** argv) {
  try {
    parser_->app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parser_->app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

int SpacetraceCli::run(std::ostream& out, std::ostream& log) {
  const SpacetraceApps& apps = parser_->apps;
  const SpacetraceCommands& commands = parser_->commands;
  if (apps.bench.figure->parsed()) return bench::run_figure_command(commands.figure, out, log);
  // A --quick study is a smoke run: it rewrites docs/fidelity.md only when --markdown asks.
  const auto markdown_given = [](const CLI::App* app) {
    return app->get_option("--markdown")->count() > 0;
  };
  if (apps.bench.closed_forms->parsed()) {
    bench::ClosedFormCommand command = commands.closed_forms;
    if (command.quick && !markdown_given(apps.bench.closed_forms)) command.markdown.clear();
    return bench::run_closed_form_command(command, out, log);
  }
  if (apps.bench.fidelity->parsed()) {
    bench::FidelityCommand command = commands.fidelity;
    if (command.quick && !markdown_given(apps.bench.fidelity)) command.markdown.clear();
    return bench::run_fidelity_command(command, out, log);
  }
  if (apps.bench.bench->parsed()) return bench::run_bench_command(commands.bench, out, log);
  if (apps.fly->parsed()) return run_fly(commands.fly, out, log);
  if (apps.animate->parsed()) return run_animate(commands.animate, log);
  if (apps.render->parsed()) {
    // Which options the command line gave, so that a --scene file fills in only the others.
    RenderCommand render = commands.render;
    for (const CLI::Option* option : apps.render->get_options())
      if (option->count() > 0) render.given.insert(option->get_name());
    if (render_is_2d(render))
      run_render_2d(render, log);
    else
      run_render(render_options(render), log);
  }
  if (apps.fan->parsed()) run_fan(commands.fan, log);
  if (apps.ray->parsed()) run_ray(commands.ray, out, log);
  if (apps.path->parsed()) run_path(commands.path, log);
  if (apps.scene_export->parsed()) run_scene_export(commands.scene_export, log);
  return kExitOk;
}

}  // namespace spacemesh::app
