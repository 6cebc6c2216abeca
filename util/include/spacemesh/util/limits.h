// Resource limits: work whose memory estimate exceeds a bound is refused before anything large is
// allocated, with a message that names the estimate, the bound and how to raise it.
#pragma once

#include <cstdint>
#include <string>

namespace spacemesh {

// The environment variable that sets the default bound for every tool ("8G", "512M", bytes).
inline constexpr const char* kMaxMemoryVariable = "SPACEMESH_MAX_MEMORY";

// Parses "4096", "512K", "512M", "4G", "1.5G", "2T" (binary units; an optional "iB" or "B"
// suffix is accepted). Throws Error naming `what` for anything else, for zero and for sizes that
// do not fit in 64 bits. `usage` selects the error kind (command line vs file/environment).
uint64_t parse_memory_size(const std::string& text, const std::string& what, bool usage = true);

// The bound when none is given: SPACEMESH_MAX_MEMORY if set (a bad value throws, naming the
// variable), otherwise half of the physical memory.
uint64_t default_memory_limit();

// "1.50 GiB", "300 MiB", for messages.
std::string format_bytes(double bytes);

// Throws Error ("<what> needs about <estimate>, more than the memory bound <limit> ...") when
// `estimated_bytes` exceeds `limit_bytes`. `how_to_shrink` says which setting to change.
void require_memory(double estimated_bytes, uint64_t limit_bytes, const std::string& what,
                    const std::string& how_to_shrink);

}  // namespace spacemesh
