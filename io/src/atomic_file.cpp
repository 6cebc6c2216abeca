#include "spacemesh/io/atomic_file.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "spacemesh/util/error.h"

namespace spacemesh {

namespace fs = std::filesystem;

AtomicOutput::AtomicOutput(const std::string& target_path) : target_path_(target_path) {
  if (target_path.empty()) throw Error("output path is empty");
  const fs::path target(target_path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(target_path + ": the output directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(target, ec)) throw Error(target_path + ": is a directory");
  // Same directory as the target, so the final rename cannot cross file systems. The extension
  // is kept because some writers (VTK) look at it.
  std::random_device rd;
  const std::string tag = std::to_string(getpid()) + "-" + std::to_string(rd() % 1000000);
  temp_path_ =
      (dir / ("." + target.stem().string() + ".tmp-" + tag + target.extension().string())).string();
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_path_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  if (!fs::is_regular_file(temp_path_, ec))
    throw Error(target_path_ + ": nothing was written (the writer produced no file)");
  fs::rename(temp_path_, target_path_, ec);
  if (ec) throw Error(target_path_ + ": cannot move the finished file into place: " + ec.message());
  committed_ = true;
}

void commit_all(const std::vector<AtomicOutput*>& outputs) {
  std::error_code ec;
  for (const AtomicOutput* output : outputs)
    if (!fs::is_regular_file(output->temp_path(), ec))
      throw Error(output->target_path() + ": nothing was written (the writer produced no file)");
  for (AtomicOutput* output : outputs) output->commit();
}

void write_file_atomically(const std::string& path, const std::string& bytes,
                           const std::function<void(double)>& progress) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    if (!f) throw Error(path + ": cannot open for writing");
    // In pieces, so that a large file (a .bases can be gigabytes) can tell how far it is.
    constexpr size_t kPiece = size_t{64} << 20;
    for (size_t at = 0; at < bytes.size() && f; at += kPiece) {
      const size_t n = std::min(kPiece, bytes.size() - at);
      f.write(bytes.data() + at, static_cast<std::streamsize>(n));
      if (progress) progress(static_cast<double>(at + n) / static_cast<double>(bytes.size()));
    }
    f.flush();
    if (!f) throw Error(path + ": write failed (disk full?)");
  }
  out.commit();
}

}  // namespace spacemesh
