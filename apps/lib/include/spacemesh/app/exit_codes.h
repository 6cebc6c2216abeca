// One exit-code policy for every CLI (docs/errors.md): 0 ok, 1 invalid input or a failed check,
// 2 usage, and 1 with a message for an unexpected exception.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace spacemesh::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalidInput = 1;  // also a failed check
inline constexpr int kExitUsage = 2;

// Runs `command` and returns its exit code; a spacemesh::Error prints "<tool>: error: <message>"
// to `log` and returns its kind's code, any other exception prints "<tool>: internal error:
// <message>" and returns kExitInvalidInput.
int run_with_exit_code(const std::string& tool, const std::function<int()>& command,
                       std::ostream& log);

}  // namespace spacemesh::app
