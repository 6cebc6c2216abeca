// spacemesh_bench: the bench subcommands on their own, until spacetrace carries them (the same
// wiring, bench/include/spacemesh/bench/bench_cli11.h). Geodesics of a spatial slice, not light.
#include <iostream>

#include "spacemesh/bench/bench_cli11.h"

int main(int argc, char** argv) {
  CLI::App app{"spacemesh_bench: fidelity against exact geodesics, and speed with baselines"};
  app.require_subcommand(1);
  spacemesh::bench::BenchCommand bench;
  spacemesh::bench::FidelityCommand fidelity;
  const auto apps = spacemesh::bench::add_bench_subcommands(app, bench, fidelity);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (apps.fidelity->parsed()) return spacemesh::bench::run_fidelity_command(fidelity, std::cout, std::cerr);
  return spacemesh::bench::run_bench_command(bench, std::cout, std::cerr);
}
