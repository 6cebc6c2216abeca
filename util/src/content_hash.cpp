#include "spacemesh/util/content_hash.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <vector>

#include "spacemesh/util/error.h"

namespace spacemesh {

std::string file_content_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the file to hash its content");
  uint64_t hash = 0xcbf29ce484222325ull;  // the FNV-1a 64-bit offset basis
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      hash ^= static_cast<unsigned char>(buffer[static_cast<size_t>(i)]);
      hash *= 0x100000001b3ull;  // the FNV 64-bit prime
    }
  }
  if (in.bad()) throw Error(path + ": read error while hashing its content");
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace spacemesh
