#include "spacemesh/util/numbers.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace spacemesh {

std::optional<double> try_parse_finite(const std::string& text) {
  if (text.empty()) return std::nullopt;
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

double parse_finite(const std::string& text, const std::string& what, ErrorKind kind) {
  const std::optional<double> value = try_parse_finite(text);
  if (!value) throw Error(what + ": '" + text + "' is not a finite number", kind);
  return *value;
}

std::string format_number(double value, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << value;
  return s.str();
}

std::string format_fixed(double value, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

}  // namespace spacemesh
