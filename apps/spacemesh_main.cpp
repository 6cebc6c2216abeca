// spacemesh: generate, check and summarise space-meshes. The options and the subcommands live in
// the app library (spacemesh/app/spacemesh_cli.h).
#include <iostream>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/spacemesh_cli.h"

int main(int argc, char** argv) {
  spacemesh::app::SpacemeshCli cli;
  if (const auto exit_code = cli.parse(argc, argv)) return *exit_code;
  return spacemesh::app::run_with_exit_code(
      "spacemesh", [&] { return cli.run(std::cout, std::cerr); }, std::cerr);
}
