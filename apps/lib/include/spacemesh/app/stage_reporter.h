// Progress of a long file operation (loading a mesh for the tracer, writing a generated mesh), in
// stages with fractions, printed only once it has taken longer than a quiet time.
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace spacemesh::app {

// The words of one kind of operation: "spacetrace", "loading", "loaded" prints
// "spacetrace: loading m.vtu: reading 50% (1.2 s, about 1.2 s left)" and, at the end,
// "spacetrace: loaded m.vtu in 2.4 s (reading 2.3 s, packing 0.1 s)".
struct StageWords {
  std::string program;  // "spacetrace", "spacemesh"
  std::string doing;    // "loading", "writing"
  std::string done;     // "loaded", "wrote"
};

// On a terminal one line rewritten in place, otherwise plain lines (one per stage, and within a
// stage at most one every 2 s); a stage with a fraction above 5% also shows the time its fraction
// says is left (an estimate from the stage's own rate). At the end of an operation that took
// longer than `quiet_seconds`, the time each stage took; one that is over sooner prints nothing.
class StageReporter {
 public:
  StageReporter(std::ostream& log, StageWords words, std::string path, bool terminal,
                double quiet_seconds = 1.0);
  ~StageReporter();  // ends a terminal line left open by a failed operation
  StageReporter(const StageReporter&) = delete;
  StageReporter& operator=(const StageReporter&) = delete;
  // fraction in [0, 1], or negative for a stage without a measure of its progress.
  void update(const std::string& stage, double fraction);
  std::function<void(const std::string&, double)> callback();  // valid while this lives
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  void close_stage(Clock::time_point now);
  std::ostream& log_;
  StageWords words_;
  std::string path_;
  bool terminal_;
  double quiet_seconds_;
  Clock::time_point start_ = Clock::now(), stage_start_ = start_, last_print_{};
  std::string stage_, printed_stage_;
  std::vector<std::pair<std::string, double>> stages_;  // finished stages and their seconds
  bool line_open_ = false;
};

}  // namespace spacemesh::app
