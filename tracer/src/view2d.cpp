// The 1D view from inside a 2D space: one geodesic per column, shaded by what it reaches.
#include "spacemesh/tracer/view2d.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace {

constexpr int kMaxColumns = 1 << 16;
constexpr int kMaxRows = 1 << 12;

// One colour per boundary id (cycled), as in the 3D render's boundary shading.
const uint8_t kPalette[4][3] = {{235, 150, 60}, {70, 130, 230}, {90, 190, 110}, {170, 100, 210}};

}  // namespace

View2D render_view_2d(const SurfaceWalker& walker, const View2DOptions& o, SurfaceRayWalker* rays) {
  if (o.width < 1 || o.width > kMaxColumns || o.height < 1 || o.height > kMaxRows)
    throw Error("a 2D view is 1 to " + std::to_string(kMaxColumns) + " columns by 1 to " +
                std::to_string(kMaxRows) + " rows, got " + std::to_string(o.width) + "x" +
                std::to_string(o.height));
  if (!(o.fov_degrees > 0 && o.fov_degrees <= 360))
    throw Error("the field of view of a 2D view must be in (0, 360] degrees");
  if (!(std::hypot(o.look[0], o.look[1]) > 0)) throw Error("the view direction must not be zero");
  if (!walker.locate(o.eye)) throw Error("the eye is off the surface (outside the chart domain)");
  View2D view;
  const double fov = o.fov_degrees * M_PI / 180;
  std::vector<SurfaceRay> launched;
  for (int c = 0; c < o.width; ++c) {
    const double turn = 0.5 * fov - (c + 0.5) * fov / o.width;
    view.turns.push_back(turn);
    launched.push_back(*walker.launch(o.eye, o.look, turn));  // the eye is on the surface
  }
  if (rays) {
    view.columns = rays->walk(launched, o.max_steps);
  } else {
    for (const SurfaceRay& ray : launched) view.columns.push_back(walker.walk(ray, o.max_steps));
  }
  double longest = 0;
  for (const Ray2DHit& hit : view.columns)
    if (hit.status == Ray2DStatus::kBoundary) longest = std::max(longest, hit.length);
  view.image.width = o.width;
  view.image.height = o.height;
  view.image.pixels.assign(3 * static_cast<size_t>(o.width) * o.height, 0);
  for (int c = 0; c < o.width; ++c) {
    const Ray2DHit& hit = view.columns[c];
    uint8_t rgb[3] = {0, 0, 0};
    if (hit.status == Ray2DStatus::kMaxSteps) {
      rgb[0] = rgb[1] = rgb[2] = 40;
    } else if (hit.status == Ray2DStatus::kBoundary) {
      const uint8_t* base = kPalette[std::max(hit.boundary, 0) % 4];
      const double angle = std::atan2(hit.chart[1], hit.chart[0]) + M_PI;  // [0, 2 pi]
      const bool light = static_cast<int>(std::floor(angle / (2 * M_PI) * 16)) % 2 == 0;
      // Nearest brightest: 1 at length 0, 0.45 at the longest hit of the view.
      const double depth = longest > 0 ? 1 - 0.55 * hit.length / longest : 1;
      const double shade = (light ? 1.0 : 0.7) * depth;
      for (int k = 0; k < 3; ++k)
        rgb[k] = static_cast<uint8_t>(std::clamp(std::lround(base[k] * shade), 0L, 255L));
    }
    for (int r = 0; r < o.height; ++r) std::copy(rgb, rgb + 3, view.image.at(c, r));
  }
  return view;
}

}  // namespace spacemesh
