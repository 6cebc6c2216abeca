#include "spacemesh/app/stage_reporter.h"

#include <iomanip>
#include <ostream>
#include <sstream>

namespace spacemesh::app {

StageReporter::StageReporter(std::ostream& log, StageWords words, std::string path, bool terminal,
                             double quiet_seconds)
    : log_(log),
      words_(std::move(words)),
      path_(std::move(path)),
      terminal_(terminal),
      quiet_seconds_(quiet_seconds) {}

StageReporter::~StageReporter() {
  if (line_open_) log_ << "\n" << std::flush;
}

std::function<void(const std::string&, double)> StageReporter::callback() {
  return [this](const std::string& stage, double fraction) { update(stage, fraction); };
}

// The first stage counts from the reporter's start, so the stages add up to the whole operation.
void StageReporter::close_stage(Clock::time_point now) {
  if (stage_.empty()) return;
  stages_.emplace_back(stage_, std::chrono::duration<double>(now - stage_start_).count());
  stage_start_ = now;
}

void StageReporter::update(const std::string& stage, double fraction) {
  const auto now = Clock::now();
  if (stage != stage_) {
    close_stage(now);
    stage_ = stage;
  }
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < quiet_seconds_) return;
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  const bool new_stage = stage != printed_stage_;
  if (!new_stage && since_print < (terminal_ ? 0.1 : 2.0)) return;
  std::ostringstream line;
  line << words_.program << ": " << words_.doing << " " << path_ << ": " << stage;
  if (fraction >= 0) line << " " << static_cast<int>(100 * fraction) << "%";
  line << " (" << std::fixed << std::setprecision(1) << elapsed << " s";
  // The stage's own rate so far, extrapolated: rough early on, so only past 5%.
  if (fraction > 0.05 && fraction < 1) {
    const double in_stage = std::chrono::duration<double>(now - stage_start_).count();
    line << ", about " << in_stage * (1 - fraction) / fraction << " s left";
  }
  line << ")";
  if (terminal_) {
    log_ << "\r" << line.str() << "\x1b[K" << std::flush;  // erase the rest of the old line
    line_open_ = true;
  } else {
    log_ << line.str() << "\n" << std::flush;
  }
  printed_stage_ = stage;
  last_print_ = now;
}

void StageReporter::finish() {
  const auto now = Clock::now();
  close_stage(now);
  stage_.clear();
  if (line_open_) log_ << "\n";
  line_open_ = false;
  const double total = std::chrono::duration<double>(now - start_).count();
  if (total < quiet_seconds_) return;
  log_ << words_.program << ": " << words_.done << " " << path_ << " in " << std::fixed
       << std::setprecision(1) << total << " s (";
  for (size_t n = 0; n < stages_.size(); ++n)
    log_ << (n ? ", " : "") << stages_[n].first << " " << std::setprecision(2) << stages_[n].second
         << " s";
  log_ << ")\n" << std::defaultfloat << std::flush;
}

}  // namespace spacemesh::app
