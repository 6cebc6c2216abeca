#include "spacemesh/app/exit_codes.h"

#include <exception>
#include <ostream>

#include "spacemesh/util/error.h"

namespace spacemesh::app {

int run_with_exit_code(const std::string& tool, const std::function<int()>& command,
                       std::ostream& log) {
  try {
    return command();
  } catch (const Error& e) {
    log << tool << ": error: " << e.what() << std::endl;
    return e.exit_code();
  } catch (const std::exception& e) {
    log << tool << ": internal error: " << e.what() << std::endl;
    return kExitInvalidInput;
  }
}

}  // namespace spacemesh::app
