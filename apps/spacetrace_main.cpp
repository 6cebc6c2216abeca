// spacetrace: look from inside a space-mesh by tracing geodesics tet by tet. This file only
// parses options; the subcommands live in the tracer library (spacemesh/tracer/cli.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "spacemesh/bench/bench_cli11.h"
#include "spacemesh/tracer/cli.h"
#include "spacemesh/util/error.h"

namespace {

constexpr const char* kPhysicsNote =
    "Rays are geodesics of a spatial slice (a Riemannian 3-space embedded in R^4), walked tet by "
    "tet in barycentric coordinates; they are not light in spacetime (no time, no redshift).";

void add_device_options(CLI::App* command, std::string& device, std::string& precision) {
  command->add_option("--device", device, "auto | cpu | opencl | opencl:P:D (platform:device)");
  command->add_option("--precision", precision,
                      "float | double (default: float on OpenCL, double on the CPU reference)");
}

void add_model_options(CLI::App* command, std::string& geodesics, std::string& launch) {
  command->add_option("--geodesics", geodesics,
                      "flat | smooth | smooth-unlifted (default: smooth where the mesh has vertex "
                      "normals, else flat)");
  command->add_option("--launch", launch,
                      "affine | smooth (default: smooth where the mesh has vertex Jacobians)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{std::string("spacetrace: render what an observer inside a space-mesh sees.\n") +
               kPhysicsNote};
  app.require_subcommand(1);
  spacemesh::RenderCommand render;
  spacemesh::RayCommand ray;
  spacemesh::PathCommand path;

  CLI::App* render_app =
      app.add_subcommand("render", "Render a pinhole image from inside the mesh");
  render_app->add_option("MESH", render.mesh, "space-mesh: .bases or .vtu")->required();
  render_app->add_option("--eye", render.eye, "camera position X,Y,Z (chart)")->required();
  render_app->add_option("--look", render.look, "view direction DX,DY,DZ (chart)")->required();
  render_app->add_option("--up", render.up, "up direction UX,UY,UZ (chart)")->capture_default_str();
  render_app->add_option("--fov", render.fov_degrees, "horizontal field of view, degrees")
      ->capture_default_str();
  render_app->add_option("--size", render.size, "image size WxH")->capture_default_str();
  render_app->add_option("-o,--output", render.output, "output PNG")->required();
  render_app
      ->add_option("--shade", render.shade,
                   "checker | position | boundary | depth | steps | texture:FILE")
      ->capture_default_str();
  render_app->add_option("--hits", render.hits, "also write per-pixel floats (OpenEXR)");
  render_app->add_option("--max-memory", render.max_memory,
                         "refuse frames needing more (e.g. 4G; default $SPACEMESH_MAX_MEMORY, "
                         "else half the RAM)");
  render_app->add_option("--max-steps", render.max_steps, "step cap per ray")
      ->capture_default_str();
  add_device_options(render_app, render.device, render.precision);
  add_model_options(render_app, render.geodesics, render.launch);

  CLI::App* ray_app = app.add_subcommand("ray", "Trace single rays and report where they end");
  ray_app->add_option("MESH", ray.mesh, "space-mesh: .bases or .vtu")->required();
  ray_app->add_option("--from", ray.from, "start X,Y,Z (chart)");
  ray_app->add_option("--dir", ray.dir, "direction DX,DY,DZ (chart vector at the start)");
  ray_app->add_option("--rays", ray.rays_file, "file of 'x y z dx dy dz' lines (needs --json)");
  ray_app->add_flag("--json", ray.json, "one JSON object per ray");
  ray_app->add_option("--max-steps", ray.max_steps, "step cap per ray")->capture_default_str();
  ray.device = "cpu";
  add_device_options(ray_app, ray.device, ray.precision);
  add_model_options(ray_app, ray.geodesics, ray.launch);

  CLI::App* path_app = app.add_subcommand("path", "Write one geodesic as a VTK polyline (.vtp)");
  path_app->add_option("MESH", path.mesh, "space-mesh: .bases or .vtu")->required();
  path_app->add_option("--from", path.from, "start X,Y,Z (chart)")->required();
  path_app->add_option("--dir", path.dir, "direction DX,DY,DZ (chart)")->required();
  path_app->add_option("-o,--output", path.output, "output .vtp")->required();
  path_app->add_option("--max-steps", path.max_steps, "step cap")->capture_default_str();
  add_model_options(path_app, path.geodesics, path.launch);

  spacemesh::bench::BenchCommand bench;
  spacemesh::bench::FidelityCommand fidelity;
  const auto bench_apps = spacemesh::bench::add_bench_subcommands(app, bench, fidelity);

  for (CLI::App* command : {render_app, ray_app, path_app, bench_apps.bench})
    command->footer(kPhysicsNote);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (bench_apps.fidelity->parsed())
      return spacemesh::bench::run_fidelity_command(fidelity, std::cout, std::cerr);
    if (bench_apps.bench->parsed())
      return spacemesh::bench::run_bench_command(bench, std::cout, std::cerr);
    if (render_app->parsed()) spacemesh::run_render(render, std::cerr);
    if (ray_app->parsed()) spacemesh::run_ray(ray, std::cout, std::cerr);
    if (path_app->parsed()) spacemesh::run_path(path, std::cerr);
  } catch (const spacemesh::Error& e) {
    std::cerr << "spacetrace: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "spacetrace: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
