// spacemesh's command line: its subcommands and options, and the call each one makes. CLI11 stays
// inside the app library.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>

namespace spacemesh::app {

class SpacemeshCli {
 public:
  SpacemeshCli();
  ~SpacemeshCli();
  // Parses the command line. Returns the exit code when the run ends here (help: 0, a bad command
  // line: 2, with CLI11's message printed), nullopt when run() should follow.
  std::optional<int> parse(int argc, char** argv);
  // Runs the parsed subcommand; returns its exit code, throws Error like the calls it makes. With
  // --spec FILE the file is read first and the command line applied again on top of it (CLI11
  // assigns only the options that were given, so every option overrides the file).
  int run(std::ostream& out, std::ostream& log);

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
};

}  // namespace spacemesh::app
