// spacetrace on 2D space-meshes (issue 16): ray, path and render dispatch here when the mesh is
// a 2D .vtu (io's is_vtu_2d) or a 2D .bases file (is_bases_2d); fan is 2D only.
#pragma once

#include <ostream>
#include <string>

#include "spacemesh/app/trace_commands.h"

namespace spacemesh::app {

// Whether `command` is for a 2D mesh; when it is not, refuses 2D-shaped input (a 2-component
// --from) given with a 3D mesh, saying so.
bool ray_is_2d(const RayCommand& command);
bool path_is_2d(const PathCommand& command);

// `spacetrace ray` on a 2D mesh: --from X,Y --dir DX,DY, or --rays FILE of "x y dx dy" lines;
// JSON shaped like the 3D answer with 2-component chart vectors and 3-component embeddings.
void run_ray_2d(const RayCommand& command, std::ostream& out, std::ostream& log);

// `spacetrace path` on a 2D mesh: the geodesic as a polyline at its R^3 positions.
void run_path_2d(const PathCommand& command, std::ostream& log);

// `spacetrace render` on a 2D mesh: the 1D view from inside as an image strip, one column per
// ray (--eye X,Y, --look DX,DY, --fov, --size WxH, --camera pinhole|panorama, -o). Flags of the
// 3D render that have no 2D meaning are usage errors. `given` holds the flags given, as
// RenderCommand::given.
bool render_is_2d(const RenderCommand& command);
void run_render_2d(const RenderCommand& command, std::ostream& log);

struct FanCommand {
  std::string mesh;
  std::string from, dir;
  double spread_deg = 30;  // total opening, measured on the surface at the start
  int count = 9;
  std::string output;  // .vtp
  int max_steps = kDefaultMaxSteps;
  double max_length = 0;  // geodesic length at which every ray ends; 0: none
  std::string geodesics;  // flat | smooth; empty: smooth
  std::string device;     // as RayCommand's; empty: cpu
};
void run_fan(const FanCommand& command, std::ostream& log);

}  // namespace spacemesh::app
