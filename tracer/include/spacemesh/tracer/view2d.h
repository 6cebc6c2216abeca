// The view from inside a 2D space (issue 16): what a being living on the surface sees is one
// dimensional, a strip in which each column is one geodesic from its eye, coloured by where it
// ends. The 2D counterpart of render.h.
#pragma once

#include <vector>

#include "spacemesh/tracer/walker2d.h"
#include "spacemesh/util/image.h"

namespace spacemesh {

struct View2DOptions {
  Vec2 eye{0, 0};   // chart point
  Vec2 look{1, 0};  // chart vector: the centre of the view
  // Opening on the surface, degrees (0 < fov <= 360); a panorama is fov 360.
  double fov_degrees = 60;
  int width = 640;  // columns: one ray each
  int height = 64;  // rows: every row of a column is the same
  int max_steps = 100000;
};

struct View2D {
  std::vector<double> turns;      // each column's angle from `look`, radians, counter-clockwise
  std::vector<Ray2DHit> columns;  // each column's geodesic
  RgbImage image;
};

// Column c looks at fov/2 - (c + 1/2) fov/width from `look`, counter-clockwise on the surface
// (the chart's orientation): the left edge of the strip is to the eye's left, as in a picture.
// A column's colour says which boundary its ray reached (outer-type boundary 0 orange, 1 blue,
// then green and violet), striped light and dark by the hit's chart angle about the origin in 16
// sectors (what a checker sky is in 3D: it shows how the view is distorted), and darkened with
// the geodesic's length (the nearest hit brightest). A ray that reaches no boundary (max_steps:
// a closed surface such as the torus) is dark grey; one that degenerates, black. Throws Error for
// an eye off the surface, a zero `look` or a bad size or fov. The columns are walked by `rays`
// (a batch walker of the same mesh: CPU or OpenCL) when given, else by `walker` itself.
View2D render_view_2d(const SurfaceWalker& walker, const View2DOptions& options,
                      SurfaceRayWalker* rays = nullptr);

}  // namespace spacemesh
