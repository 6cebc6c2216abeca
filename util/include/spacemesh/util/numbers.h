// Reading and writing numbers the same way everywhere: whole-string finite parsing with errors
// that name what was being read, and shortest-faithful or fixed formatting for messages, JSON
// and tables.
#pragma once

#include <optional>
#include <string>

#include "spacemesh/util/error.h"

namespace spacemesh {

// The whole of `text` as a finite double, or nullopt (empty, trailing characters, NaN, Inf,
// out of range).
std::optional<double> try_parse_finite(const std::string& text);

// The same, throwing Error(kind) "<what>: '<text>' is not a finite number" on failure.
double parse_finite(const std::string& text, const std::string& what,
                    ErrorKind kind = ErrorKind::kInvalidInput);

// `digits` significant digits, as std::ostream with setprecision writes them ("0.5", "1e-05").
std::string format_number(double value, int digits = 6);

// `digits` digits after the point ("0.500").
std::string format_fixed(double value, int digits);

}  // namespace spacemesh
