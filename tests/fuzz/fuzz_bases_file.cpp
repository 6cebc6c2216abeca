// Fuzzes the .bases loader (read_bases_file) and, for files it accepts, what the tracer does with
// them next: locating points, starting rays and walking them on the CPU reference. The loader
// promises that after validation every index the walk follows is in range; this checks it.
//
// Random bytes almost never carry a valid checksum, which would stop every input at the first
// check. So inputs long enough to have a header get the header's file size and the trailing
// FNV-1a checksum rewritten before loading: the fuzzer then explores the validation behind them.
// (The checksum and size checks themselves are covered by tests/tracer and tests/bad_input.)
#include <cstring>
#include <vector>

#include "fuzz_input_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/tracer/camera.h"
#include "spacemesh/tracer/walker.h"
#include "spacemesh/util/error.h"

namespace {

void reseal(std::vector<uint8_t>& bytes) {
  const uint64_t size = bytes.size();
  for (int n = 0; n < 8; ++n) bytes[40 + n] = static_cast<uint8_t>((size >> (8 * n)) & 0xff);
  uint64_t hash = 0xcbf29ce484222325ull;
  for (size_t n = 0; n + 8 < bytes.size(); ++n) {
    hash ^= bytes[n];
    hash *= 0x100000001b3ull;
  }
  for (int n = 0; n < 8; ++n)
    bytes[bytes.size() - 8 + n] = static_cast<uint8_t>((hash >> (8 * n)) & 0xff);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  if (bytes.size() >= 64 + 8) reseal(bytes);
  const std::string path = spacemesh::fuzz::write_input("input.bases", bytes.data(), bytes.size());
  spacemesh::PackedMesh mesh;
  try {
    mesh = spacemesh::read_bases_file(path);
  } catch (const spacemesh::Error&) {
    return 0;  // rejected with a message: the expected outcome for almost every input
  }
  // Accepted: every tet's centroid must be locatable and a short walk from it must stay inside
  // the buffers (ASan would see an out-of-range base index).
  const spacemesh::PointLocator locator(mesh);
  std::vector<spacemesh::RayStart> rays;
  for (size_t t = 0; t < mesh.tets.size() && rays.size() < 4; ++t) {
    spacemesh::Vec3 centre{0, 0, 0};
    for (int32_t v : mesh.tets[t])
      for (int c = 0; c < 3; ++c) centre[c] += 0.25 * mesh.chart[v][c];
    try {
      if (auto ray = spacemesh::chart_ray(mesh, locator, centre, {1, 0.3, 0.1}))
        rays.push_back(*ray);
    } catch (const spacemesh::Error&) {
    }
  }
  spacemesh::make_cpu_walker(mesh, spacemesh::Precision::kDouble, 1)->walk(rays, 1000);
  return 0;
}
