// spacetrace's command line: its subcommands and options, and the call each one makes. CLI11
// stays inside the app library.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>

namespace spacemesh::app {

class SpacetraceCli {
 public:
  SpacetraceCli();
  ~SpacetraceCli();
  // Parses the command line. Returns the exit code when the run ends here (help: 0, a bad command
  // line: 2, with CLI11's message printed), nullopt when run() should follow.
  std::optional<int> parse(int argc, char** argv);
  // Runs the parsed subcommand; returns its exit code, throws Error like the calls it makes.
  int run(std::ostream& out, std::ostream& log);

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
};

}  // namespace spacemesh::app
