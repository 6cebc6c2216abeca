// Outputs are written to a temporary file beside the target and renamed into place, so a failed
// run never leaves half a file and never clobbers an existing output.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace spacemesh {

class AtomicOutput {
 public:
  explicit AtomicOutput(const std::string& target_path);
  ~AtomicOutput();  // removes the temporary file unless commit() succeeded
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  const std::string& temp_path() const { return temp_path_; }
  const std::string& target_path() const { return target_path_; }
  void commit();  // renames the temporary file onto the target; throws Error on failure

 private:
  std::string target_path_;
  std::string temp_path_;
  bool committed_ = false;
};

// Commits several outputs of one run together: every temporary file is checked to exist before
// any is moved into place, so a writer that failed leaves all targets untouched. (Only a file
// system failure between the check and the last rename could leave some moved and some not.)
void commit_all(const std::vector<AtomicOutput*>& outputs);

// Writes `bytes` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& bytes,
                           const std::function<void(double)>& progress = {});

}  // namespace spacemesh
