// `spacetrace bench figure`: the flat walk, the smooth models (linear and quadratic normals) and
// the exact geodesics of one view, side by side, with each walked panel scored pixel by pixel
// against the exact one.
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "bench_internal.h"
#include "spacemesh/bench/bench_cli.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/tracer/render.h"
#include "spacemesh/tracer/smooth.h"
#include "spacemesh/util/timing.h"

namespace spacemesh::bench {

namespace {

namespace ref = reference;

struct Panel {
  std::string name;  // "flat", "smooth", "smooth-quadratic"
  GeodesicModel geodesics;
  LaunchModel launch;
};

// The exact exits shaded as shade_hits shades walked hits, with the mesh's boundary centres, so
// that the panels differ only where the exits do.
RgbImage shade_exact(const PackedMesh& packed, const std::vector<ref::ExitResult>& exact, int width,
                     int height) {
  const std::vector<Vec3> centres = boundary_centres(packed);
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(3 * exact.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const ref::ExitResult& e = exact[static_cast<size_t>(y) * width + x];
      uint8_t* px = image.at(x, y);
      const int32_t id = static_cast<int32_t>(e.boundary);
      if (e.boundary == ref::ExitBoundary::kNoExit || id >= static_cast<int32_t>(centres.size())) {
        std::copy(kMaxStepsColor, kMaxStepsColor + 3, px);
        continue;
      }
      checker_colour(id, e.point, centres[id], px);
    }
  return image;
}

// The share of pixels whose colour equals the exact panel's.
double same_colour(const RgbImage& a, const RgbImage& b) {
  size_t same = 0;
  const size_t pixels = a.pixels.size() / 3;
  for (size_t n = 0; n < pixels; ++n)
    same += a.pixels[3 * n] == b.pixels[3 * n] && a.pixels[3 * n + 1] == b.pixels[3 * n + 1] &&
            a.pixels[3 * n + 2] == b.pixels[3 * n + 2];
  return pixels ? static_cast<double>(same) / static_cast<double>(pixels) : 0;
}

// The panels left to right with a 2-pixel black gap between them.
RgbImage side_by_side(const std::vector<RgbImage>& panels) {
  constexpr int kGap = 2;
  RgbImage out;
  out.height = panels.front().height;
  out.width = 0;
  for (const RgbImage& p : panels) out.width += p.width;
  out.width += kGap * static_cast<int>(panels.size() - 1);
  out.pixels.assign(3 * static_cast<size_t>(out.width) * out.height, 0);
  int left = 0;
  for (const RgbImage& p : panels) {
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) std::copy(p.at(x, y), p.at(x, y) + 3, out.at(left + x, y));
    left += p.width + kGap;
  }
  return out;
}

std::string percent(double share) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << 100 * share << "%";
  return s.str();
}

}  // namespace

int run_figure_command(const FigureCommand& command, std::ostream& out, std::ostream& log) {
  try {
    const SpaceSpec spec = parse_spec_file(command.spec);
    const ref::RadialSpace radial = radial_reference(spec);
    GenerateOptions generate;
    generate.quiet = true;
    generate.run_checks = false;
    log << "bench figure: meshing " << command.spec << std::endl;
    const GenerateResult result = generate_space(spec, generate);
    const PackedMesh packed = pack_bases(result.mesh);
    const PointLocator locator(packed);

    CameraSpec camera;
    camera.eye = {command.eye[0], command.eye[1], command.eye[2]};
    camera.look = {command.look[0], command.look[1], command.look[2]};
    camera.up = {command.up[0], command.up[1], command.up[2]};
    camera.fov_degrees = command.fov_degrees;
    camera.width = command.width;
    camera.height = command.height;

    log << "bench figure: exact geodesics of " << command.width << "x" << command.height
        << " pixels" << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ref::ExitResult> exact = exact_view(spec, radial, camera);
    const double exact_seconds = seconds_since(t0);
    const RgbImage exact_image = shade_exact(packed, exact, command.width, command.height);

    nlohmann::ordered_json report = {{"spec", command.spec},
                                     {"space", spec.space},
                                     {"tets", packed.tets.size()},
                                     {"size", {command.width, command.height}},
                                     {"exact_seconds", exact_seconds}};
    std::vector<RgbImage> panels;
    std::vector<Panel> walked = {
        {"flat", GeodesicModel::kFlat, LaunchModel::kAffine},
        {"smooth", GeodesicModel::kSmooth, LaunchModel::kSmooth},
        {"smooth-quadratic", GeodesicModel::kSmoothQuadratic, LaunchModel::kSmooth}};
    // Where the connection is the space's default (its chart metric is regular on the mesh), it
    // gets a panel too, before the exact one; it starts with the affine launch, as it must.
    if (default_geodesic_model(packed).model == GeodesicModel::kConnection)
      walked.push_back({"connection", GeodesicModel::kConnection, LaunchModel::kAffine});
    std::string panel_names;
    for (const Panel& panel : walked) panel_names += panel.name + " | ";
    for (const Panel& panel : walked) {
      CameraSpec view = camera;
      view.launch = panel.launch;
      view.geodesics = panel.geodesics;
      const Camera walk_camera(packed, locator, view);
      auto walker = make_cpu_walker(packed, Precision::kDouble, 0, panel.geodesics);
      log << "bench figure: " << walker->description() << std::endl;
      const std::vector<RayHit> hits = trace_frame(walk_camera, *walker, FrameOptions{});
      const ViewScore score = score_view(packed, radial, reference_chart(spec), exact, hits);
      const RgbImage image = shade_hits(packed, hits, command.width, command.height, ShadeSpec{});
      const RayStatusCounts counts(hits);
      report[panel.name] = {{"same_colour_as_exact", same_colour(image, exact_image)},
                            {"within_0_1_deg", score.within_0_1_deg},
                            {"within_0_5_deg", score.within_0_5_deg},
                            {"median_degrees", score.median_degrees},
                            {"wrong_boundary", score.wrong_boundary},
                            {"degenerate", counts[RayStatus::kDegenerate]},
                            {"max_steps", counts[RayStatus::kMaxSteps]}};
      panels.push_back(image);
    }
    panels.push_back(exact_image);
    write_png(side_by_side(panels), command.output);

    if (command.json) {
      out << report.dump(2) << "\n";
    } else {
      out << "figure: " << command.output << " (" << spec.space << ", " << packed.tets.size()
          << " tets, " << command.width << "x" << command.height << " per panel: " << panel_names
          << "exact)\n";
      out << "| panel | same colour as exact | exit within 0.1 deg | within 0.5 deg | median "
             "(deg) | wrong boundary | degenerate |\n|---|---|---|---|---|---|---|\n";
      for (const Panel& panel : walked) {
        const auto& r = report[panel.name];
        out << "| " << panel.name << " | " << percent(r["same_colour_as_exact"].get<double>())
            << " | " << percent(r["within_0_1_deg"].get<double>()) << " | "
            << percent(r["within_0_5_deg"].get<double>()) << " | "
            << r["median_degrees"].get<double>() << " | " << r["wrong_boundary"].get<size_t>()
            << " | " << r["degenerate"].get<size_t>() << " |\n";
      }
    }
    return 0;
  } catch (const std::exception& e) {
    log << "bench figure: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace spacemesh::bench
