// One error type for the whole library, so apps can map failures to exit codes in one place.
#pragma once

#include <stdexcept>
#include <string>

namespace spacemesh {

enum class ErrorKind {
  kInvalidInput = 1,  // bad file, field, value or failed check: exit code 1
  kUsage = 2,         // bad command line: exit code 2
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorKind kind = ErrorKind::kInvalidInput)
      : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

}  // namespace spacemesh
