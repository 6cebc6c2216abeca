// A content hash of a file, so a stored spec can tell whether an input file (a surface) still
// holds what the mesh was made from. FNV-1a over the bytes, 64 bits: it detects a changed file,
// it is not a cryptographic digest and does not try to be one.
#pragma once

#include <string>

namespace spacemesh {

// "fnv1a64:" followed by 16 lower-case hex digits. Throws Error naming the file if it cannot be
// read.
std::string file_content_hash(const std::string& path);

}  // namespace spacemesh
