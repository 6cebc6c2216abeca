// spacemesh's commands on 2D space-meshes (issue 16): generate --dim 2, and check / info of a 2D
// .vtu (the CLI dispatches on the file: io's is_vtu_2d).
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace spacemesh::app {

struct Generate2DCommand {
  std::string space;
  std::vector<std::string> params;          // "NAME=VALUE", from --param
  std::map<std::string, double> shortcuts;  // --rs, --r-in, --r-out given
  std::string domain;                       // flat, expr: disc:R | annulus:R0,R1 | box:X0,Y0,X1,Y1
  std::string w;                            // expr: z = f(x, y), from --w
  double max_edge = 0;                      // 0: the space's default
  std::string surface;                      // surface: the triangle surface file (--surface)
  std::string output;
  std::string bases_output;  // --bases: also the 2D .bases file (io/bases_2d_file.h)
  bool no_check = false, quiet = false;
};
// Generates, checks and writes the 2D mesh; a failed check writes nothing (unless no_check).
void run_generate_2d(const Generate2DCommand& command, std::ostream& out, std::ostream& log);

// Prints the 2D check report (text or JSON); returns whether every check passed.
bool run_check_2d(const std::string& mesh_path, bool json, std::ostream& out);

// Counts and boundaries of a 2D mesh.
void run_info_2d(const std::string& mesh_path, bool json, std::ostream& out);

}  // namespace spacemesh::app
