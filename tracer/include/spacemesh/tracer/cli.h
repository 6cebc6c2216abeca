// The spacetrace subcommands as library calls, so apps/spacetrace_main.cpp only parses options.
// Every failure is a spacemesh::Error (usage errors: ErrorKind::kUsage).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "spacemesh/meshing/space_mesh.h"

namespace spacemesh {

// "X,Y,Z" -> Vec3; Error (usage) naming `option` otherwise.
Vec3 parse_vec3(const std::string& text, const std::string& option);

inline constexpr int kDefaultMaxSteps = 100000;

struct RenderCommand {
  std::string mesh;
  std::string eye, look, up = "0,0,1";
  double fov_degrees = 60;
  std::string size = "640x480";
  std::string output;
  std::string shade = "checker";
  std::string hits;  // optional .exr
  int max_steps = kDefaultMaxSteps;
  std::string device = "auto";
  std::string precision;   // empty: float on OpenCL, double on the CPU
  std::string max_memory;  // "4G"; empty: $SPACEMESH_MAX_MEMORY, else half the RAM
  std::string geodesics;   // flat | smooth | smooth-unlifted; empty: smooth where the mesh can
  std::string launch;      // affine | smooth; empty: smooth where the mesh has Jacobians
};
void run_render(const RenderCommand& command, std::ostream& log);

struct RayCommand {
  std::string mesh;
  std::string from, dir;  // one ray
  std::string rays_file;  // or many: "x y z dx dy dz" per line
  bool json = false;
  int max_steps = kDefaultMaxSteps;
  std::string device = "cpu";
  std::string precision;
  std::string geodesics, launch;  // as in RenderCommand
};
void run_ray(const RayCommand& command, std::ostream& out, std::ostream& log);

struct PathCommand {
  std::string mesh;
  std::string from, dir;
  std::string output;
  int max_steps = kDefaultMaxSteps;
  std::string geodesics, launch;  // as in RenderCommand
};
void run_path(const PathCommand& command, std::ostream& log);

}  // namespace spacemesh
