// Command-line text to typed values, for both CLIs. Errors name the flag the text came from
// (ErrorKind::kUsage), since only apps/ speaks in flags.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "spacemesh/tracer/render.h"
#include "spacemesh/util/error.h"
#include "spacemesh/util/vec.h"

namespace spacemesh::app {

// "X,Y,Z" -> Vec3.
Vec3 parse_vec3(const std::string& text, const std::string& flag);

struct ImageSize {
  int width = 0, height = 0;
};
inline constexpr int kMaxImageSide = 16384;
// "WxH" with whole numbers 1..kMaxImageSide.
ImageSize parse_size(const std::string& text, const std::string& flag);

// "checker|position|boundary|depth|steps|texture:LIST". LIST is one FILE (taken whole, for
// every boundary), or, when it holds an '=', comma-separated entries KEY=FILE (KEY a boundary id
// or name) with at most one bare FILE for the boundaries not named. The images themselves are
// read by the caller (through io) into ShadeSpec; keys are matched to the mesh once it is loaded.
struct ShadeChoice {
  ShadeKind kind = ShadeKind::kChecker;
  std::string texture_path;                                            // for kTexture; may be empty
  std::vector<std::pair<std::string, std::string>> boundary_textures;  // KEY, FILE
};
ShadeChoice parse_shade(const std::string& text, const std::string& flag);

// "DEG" (a yaw) or "YAW,PITCH,ROLL", degrees, for ShadeSpec::sky_yaw_pitch_roll_degrees.
std::array<double, 3> parse_sky_rotation(const std::string& text, const std::string& flag);

void require_positive_steps(int max_steps, const std::string& flag);
// --max-length: a finite length >= 0 (0: no bound), else a usage error naming the flag.
double checked_max_length(double max_length);

// A library parameter name and the flag that sets it.
using FlagNames = std::vector<std::pair<std::string, std::string>>;

// Library errors name parameters (`look`, `fov`); a CLI reports flags. Returns `error` with every
// known parameter name that opens the message, or follows " and ", replaced by its flag (so
// "look (1, 0, 0) and up (0, 0, 1) are parallel" reads "--look ... and --up ..."); the kind is
// kept. Other words are left alone, so a parameter name inside the prose is not rewritten.
Error with_flag_names(const Error& error, const FlagNames& flags);

}  // namespace spacemesh::app
