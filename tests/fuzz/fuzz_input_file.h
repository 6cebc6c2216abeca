// The loaders under test read files by path, so each fuzz input is written to a file first: one
// per process, in a private temporary directory that is removed at exit. A from-memory entry
// point would skip the file system and run faster (see docs/errors.md).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace spacemesh::fuzz {

inline void remove_scratch_dir();

inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "spacemesh_fuzz_XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    return std::filesystem::path(pattern);
  }();
  // Registered after `dir` is constructed, so it runs before `dir` is destroyed.
  static const bool registered = std::atexit(remove_scratch_dir) == 0;
  (void)registered;
  return dir;
}

inline void remove_scratch_dir() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_dir(), ec);
}

// Writes the input to scratch_dir()/name and returns the path.
inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness itself failed, not the code under test
  return path;
}

}  // namespace spacemesh::fuzz
