#include "spacemesh/util/content_hash.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <vector>

#include "spacemesh/util/error.h"

namespace spacemesh {

uint64_t fnv1a64(const void* data, size_t size, uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t n = 0; n < size; ++n) {
    hash ^= bytes[n];
    hash *= 0x100000001b3ull;  // the FNV 64-bit prime
  }
  return hash;
}

std::string file_content_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the file to hash its content");
  uint64_t hash = kFnv1a64Offset;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = fnv1a64(buffer.data(), static_cast<size_t>(in.gcount()), hash);
  }
  if (in.bad()) throw Error(path + ": read error while hashing its content");
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace spacemesh
