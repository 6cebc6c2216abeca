// Memory bounds: parsing sizes, the default bound, and the refusal message.
#include "spacemesh/util/limits.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "spacemesh/util/error.h"

namespace spacemesh {

uint64_t parse_memory_size(const std::string& text, const std::string& what, bool usage) {
  const ErrorKind kind = usage ? ErrorKind::kUsage : ErrorKind::kInvalidInput;
  auto bad = [&](const std::string& why) {
    return Error(
        what + ": '" + text + "' " + why + " (expected bytes or a size such as 512M, 4G, 1.5G)",
        kind);
  };
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad("is not a memory size");
  }
  // stod accepts "inf", "nan" and hex floats; a size is a plain decimal number.
  for (size_t n = 0; n < used; ++n)
    if (!std::isdigit(static_cast<unsigned char>(text[n])) && text[n] != '.' && text[n] != ' ')
      throw bad("is not a memory size");
  std::string unit = text.substr(used);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (!unit.empty() && std::string("KMGT").find(unit[0]) != std::string::npos) {
    scale = std::pow(1024.0, 1 + static_cast<int>(std::string("KMGT").find(unit[0])));
    unit = unit.substr(1);
  }
  if (!unit.empty() && unit != "B" && unit != "IB") throw bad("has an unknown unit");
  const double bytes = value * scale;
  if (!(bytes >= 1)) throw bad("must be at least one byte");
  if (bytes >= 18446744073709551615.0) throw bad("is too large");
  return static_cast<uint64_t>(bytes);
}

uint64_t default_memory_limit() {
  if (const char* env = std::getenv(kMaxMemoryVariable); env && *env)
    return parse_memory_size(env, kMaxMemoryVariable, false);
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  // Half the machine leaves room for everything else it runs; 4 GiB if it cannot say.
  if (pages <= 0 || page_size <= 0) return uint64_t{4} << 30;
  return static_cast<uint64_t>(pages) * static_cast<uint64_t>(page_size) / 2;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.2f %s", bytes, units[u]);
  return text;
}

void require_memory(double estimated_bytes, uint64_t limit_bytes, const std::string& what,
                    const std::string& how_to_shrink) {
  if (estimated_bytes <= static_cast<double>(limit_bytes)) return;
  const std::string estimate =
      std::isfinite(estimated_bytes) ? format_bytes(estimated_bytes) : "an unbounded amount";
  throw Error(what + " needs about " + estimate + " of memory, more than the bound of " +
              format_bytes(static_cast<double>(limit_bytes)) + "; " + how_to_shrink +
              ", or raise the bound with --max-memory SIZE or " + kMaxMemoryVariable);
}

}  // namespace spacemesh
