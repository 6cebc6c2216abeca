// Fuzzes the ray-file parser of `spacetrace ray --rays FILE --json` through the public command
// (run_ray), against a small fixed box mesh: parsing, the outside/zero-direction cases and the
// JSON writer. The parser is not exposed on its own, so accepted files are also traced, with a
// small step cap to keep each run short. The box is a checked-in .bases (SPACEMESH_FUZZ_BOX), so
// this target needs neither TetGen nor generate_space.
#include <sstream>

#include "fuzz_input_file.h"
#include "spacemesh/app/trace_commands.h"
#include "spacemesh/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  spacemesh::app::RayCommand command;
  command.mesh = SPACEMESH_FUZZ_BOX;
  command.rays_file = spacemesh::fuzz::write_input("input.rays", data, size);
  command.json = true;
  command.max_steps = 200;
  std::ostringstream out, log;
  try {
    spacemesh::app::run_ray(command, out, log);
  } catch (const spacemesh::Error&) {
  }
  return 0;
}
