// A content hash of a file, so a stored spec can tell whether an input file (a surface) still
// holds what the mesh was made from. FNV-1a over the bytes, 64 bits: it detects a changed file,
// it is not a cryptographic digest and does not try to be one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace spacemesh {

inline constexpr uint64_t kFnv1a64Offset = 0xcbf29ce484222325ull;  // the FNV-1a offset basis

// FNV-1a 64 of `size` bytes, continuing from `hash` (so a long input can be hashed in pieces).
uint64_t fnv1a64(const void* data, size_t size, uint64_t hash = kFnv1a64Offset);

// "fnv1a64:" followed by 16 lower-case hex digits. Throws Error naming the file if it cannot be
// read.
std::string file_content_hash(const std::string& path);

}  // namespace spacemesh
