// spacetrace: look from inside a space-mesh by tracing geodesics tet by tet. The options and the
// subcommands live in the app library (spacemesh/app/spacetrace_cli.h).
#include <iostream>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/spacetrace_cli.h"

int main(int argc, char** argv) {
  spacemesh::app::SpacetraceCli cli;
  if (const auto exit_code = cli.parse(argc, argv)) return *exit_code;
  return spacemesh::app::run_with_exit_code(
      "spacetrace", [&] { return cli.run(std::cout, std::cerr); }, std::cerr);
}
