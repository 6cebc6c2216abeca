// Writes the generated rows of the bad-input matrix into a work directory: a good flat box mesh
// (box.vtu, box.bases) and, from it, one corrupt file per row, and textures (good, cut short, not
// an image). The .bases variants are edited byte by byte following docs/bases_format.md (not the
// tracer's own reader), and most are resealed with a fresh FNV-1a checksum so that the edit
// reaches the validation behind the checksum: a corrupt-but-plausible file, not just a damaged
// one.
//
// usage: make_bad_inputs WORK_DIR
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "spacemesh/io/bases_2d_file.h"
#include "spacemesh/io/bases_file.h"
#include "spacemesh/io/image_io.h"
#include "spacemesh/io/vtu_io.h"
#include "spacemesh/meshing/space_mesh_2d.h"
#include "spacemesh/meshing/spaces.h"

namespace fs = std::filesystem;
using namespace spacemesh;

namespace {

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// Little-endian fields of a .bases file, by byte offset.
uint64_t get_u64(const std::string& b, size_t at) {
  uint64_t x = 0;
  for (int n = 0; n < 8; ++n) x |= uint64_t{static_cast<unsigned char>(b[at + n])} << (8 * n);
  return x;
}
uint32_t get_u32(const std::string& b, size_t at) {
  uint32_t x = 0;
  for (int n = 0; n < 4; ++n) x |= uint32_t{static_cast<unsigned char>(b[at + n])} << (8 * n);
  return x;
}
void put_u64(std::string& b, size_t at, uint64_t x) {
  for (int n = 0; n < 8; ++n) b[at + n] = static_cast<char>((x >> (8 * n)) & 0xff);
}
void put_u32(std::string& b, size_t at, uint32_t x) {
  for (int n = 0; n < 4; ++n) b[at + n] = static_cast<char>((x >> (8 * n)) & 0xff);
}
void put_i32(std::string& b, size_t at, int32_t x) {
  put_u32(b, at, static_cast<uint32_t>(x));
}
int32_t get_i32(const std::string& b, size_t at) {
  return static_cast<int32_t>(get_u32(b, at));
}
double get_f64(const std::string& b, size_t at) {
  const uint64_t bits = get_u64(b, at);
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
void put_f64(std::string& b, size_t at, double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  put_u64(b, at, bits);
}

// The trailing checksum: FNV-1a 64 of every byte before it.
void reseal(std::string& b) {
  uint64_t hash = 0xcbf29ce484222325ull;
  for (size_t n = 0; n + 8 < b.size(); ++n) {
    hash ^= static_cast<unsigned char>(b[n]);
    hash *= 0x100000001b3ull;
  }
  put_u64(b, b.size() - 8, hash);
}

// Byte offset of the section-table entry and of the payload of section `id`.
size_t section_entry(const std::string& b, uint32_t id) {
  const uint32_t count = get_u32(b, 12);
  for (uint32_t n = 0; n < count; ++n)
    if (get_u32(b, 64 + 24 * n) == id) return 64 + 24 * n;
  throw std::runtime_error("no section " + std::to_string(id));
}
size_t section(const std::string& b, uint32_t id) {
  return get_u64(b, section_entry(b, id) + 8);
}

constexpr uint32_t kBases = 1, kTets = 2, kFaceBoundary = 3, kChart = 4, kEmbedding = 5, kNames = 6,
                   kVertexNormals = 8;
constexpr size_t kRecord = 64;  // one base: f64 d g h i j k, i32 next prev pair cpair
constexpr size_t kCpair = 60, kPair = 56, kNext = 48, kFrameK = 40;

void write_bases_rows(const fs::path& dir, const std::string& good) {
  const size_t bases = section(good, kBases);
  const uint64_t tet_count = get_u64(good, 16);
  const uint64_t vertex_count = get_u64(good, 24);
  const uint64_t base_count = 12 * tet_count;
  auto row = [&](const std::string& name, auto edit, bool seal = true) {
    std::string b = good;
    edit(b);
    if (seal) reseal(b);
    write_file(dir / (name + ".bases"), b);
  };

  // Damaged files: the checks before the checksum, and the checksum itself.
  write_file(dir / "truncated.bases", good.substr(0, good.size() / 2));
  write_file(dir / "too_short.bases", good.substr(0, 40));
  write_file(dir / "extended.bases", good + std::string(8, '\0'));
  row(
      "bad_magic", [](std::string& b) { b[0] = 'X'; }, false);
  row("wrong_version", [](std::string& b) { put_u32(b, 8, 3); });
  row(
      "flipped_byte", [&](std::string& b) { b[bases + 100] ^= 0x20; }, false);
  write_file(dir / "empty.bases", "");

  // Structure: sections, counts and sizes that would make a reader allocate or read wildly.
  row("implausible_section_count", [](std::string& b) { put_u32(b, 12, 100000); });
  row("section_outside_file",
      [&](std::string& b) { put_u64(b, section_entry(b, kBases) + 8, uint64_t{1} << 40); });
  row("huge_tet_count", [](std::string& b) { put_u64(b, 16, uint64_t{1} << 60); });
  row("missing_section", [&](std::string& b) { put_u32(b, section_entry(b, kChart), 99); });
  row("wrong_element_size", [&](std::string& b) { put_u32(b, section_entry(b, kTets) + 4, 12); });
  row("name_count_mismatch", [](std::string& b) { put_u64(b, 32, get_u64(b, 32) + 1); });
  row("name_length_past_end",
      [&](std::string& b) { put_u32(b, section(b, kNames) + 4, 0x7fffffff); });

  // Indices out of range.
  row("tet_vertex_out_of_range", [&](std::string& b) {
    put_i32(b, section(b, kTets) + 12, static_cast<int32_t>(vertex_count + 100));
  });
  row("tet_vertex_negative", [&](std::string& b) { put_i32(b, section(b, kTets) + 16, -5); });
  row("next_out_of_range", [&](std::string& b) { put_i32(b, bases + 5 * kRecord + kNext, -7); });
  // A base whose cpair is interior; the rows below break exactly that link.
  size_t interior = 0;
  while (get_i32(good, bases + interior * kRecord + kCpair) < 0) ++interior;
  const int32_t partner = get_i32(good, bases + interior * kRecord + kCpair);
  row("cpair_out_of_range", [&](std::string& b) {
    put_i32(b, bases + interior * kRecord + kCpair, static_cast<int32_t>(base_count + 7));
  });

  // Links that are in range but wrong: pair and cpair that are not involutions.
  row("pair_not_involution", [&](std::string& b) {
    put_i32(b, bases + 0 * kRecord + kPair, 4);  // base 4 is in the same tet, but not 0's pair
  });
  row("cpair_not_involution", [&](std::string& b) {
    // Point at a base of a third tet whose own cpair leads elsewhere: every index stays valid.
    for (uint64_t x = 0; x < base_count; ++x) {
      const int32_t other = get_i32(good, bases + x * kRecord + kCpair);
      if (x / 12 != interior / 12 && x / 12 != static_cast<uint64_t>(partner) / 12 && other >= 0 &&
          static_cast<uint64_t>(other) != interior) {
        put_i32(b, bases + interior * kRecord + kCpair, static_cast<int32_t>(x));
        return;
      }
    }
    throw std::runtime_error("no base for cpair_not_involution");
  });

  // Non-finite floats and zero-volume records.
  row("nan_frame", [&](std::string& b) {
    put_f64(b, bases + 2 * kRecord, std::numeric_limits<double>::quiet_NaN());
  });
  row("inf_chart", [&](std::string& b) {
    put_f64(b, section(b, kChart), std::numeric_limits<double>::infinity());
  });
  row("nan_embedding", [&](std::string& b) {
    put_f64(b, section(b, kEmbedding) + 32 + 24, std::numeric_limits<double>::quiet_NaN());
  });
  row("zero_volume_record", [&](std::string& b) { put_f64(b, bases + 3 * kRecord + kFrameK, 0); });
  row("collapsed_tet", [&](std::string& b) {
    // Every vertex of tet 0 moved to the position of its first vertex in R^4: a zero-volume
    // tet whose frames can no longer match.
    const size_t tets = section(b, kTets), embedding = section(b, kEmbedding);
    const int32_t first = get_i32(b, tets);
    for (int k = 1; k < 4; ++k) {
      const int32_t v = get_i32(b, tets + 4 * k);
      for (int c = 0; c < 4; ++c)
        put_f64(b, embedding + 32 * v + 8 * c, get_f64(b, embedding + 32 * first + 8 * c));
    }
  });

  // Boundary ids.
  row("boundary_id_out_of_range", [&](std::string& b) {
    const size_t faces = section(b, kFaceBoundary);
    for (uint64_t f = 0; f < 4 * tet_count; ++f)
      if (get_i32(b, faces + 4 * f) >= 0) {
        put_i32(b, faces + 4 * f, 50);
        return;
      }
  });
  row("interior_face_with_boundary_id",
      [&](std::string& b) { put_i32(b, section(b, kFaceBoundary) + 4 * (interior / 3), 0); });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_bad_inputs WORK_DIR\n";
    return 2;
  }
  try {
    const fs::path dir = argv[1];
    fs::create_directories(dir / "bases");
    SpaceSpec spec;
    spec.space = "flat";
    spec.resolution.max_volume = 0.05;
    GenerateOptions options;
    options.quiet = true;
    SpaceMesh mesh = generate_space(spec, options).mesh;
    write_vtu(mesh, (dir / "box.vtu").string());
    write_bases_file(mesh, (dir / "box.bases").string());
    write_bases_rows(dir / "bases", read_file(dir / "box.bases"));
    // A version-2 file whose vertex 1 has a normal of length 2: the flat box's normal is e_w
    // and its Jacobian the identity.
    SpaceMesh smooth = mesh;
    smooth.vertex_normals.assign(mesh.chart.size(), Vec4{0, 0, 0, 1});
    smooth.vertex_jacobians.assign(mesh.chart.size(),
                                   {Vec4{1, 0, 0, 0}, Vec4{0, 1, 0, 0}, Vec4{0, 0, 1, 0}});
    write_bases_file(smooth, (dir / "box_smooth.bases").string());
    std::string non_unit = read_file(dir / "box_smooth.bases");
    put_f64(non_unit, section(non_unit, kVertexNormals) + 32 * 1 + 24, 2.0);
    reseal(non_unit);
    write_file(dir / "bases" / "non_unit_normal.bases", non_unit);

    // .vtu rows that need binary data or a real file: a NaN in the embedding (ASCII VTK cannot
    // spell it) and a file cut in half in transit.
    const std::string vtu = read_file(dir / "box.vtu");
    write_file(dir / "truncated.vtu", vtu.substr(0, vtu.size() / 2));
    mesh.embedding[3][1] = std::numeric_limits<double>::quiet_NaN();
    write_vtu(mesh, (dir / "nan_embedding.vtu").string());

    // Meshes that read and pack but that spacemesh's checks reject, as .vtu and .bases: every tet
    // negatively oriented in the chart, one interior vertex's chart point moved far outside
    // (its tets turn over), and a boundary that is not closed.
    mesh.embedding[3][1] = 0;  // the NaN above was for nan_embedding.vtu only
    {
      SpaceMesh negative = mesh;
      for (Tet& t : negative.tets) std::swap(t[1], t[2]);
      compute_neighbors(negative);
      rebuild_boundary_faces(negative);
      write_vtu(negative, (dir / "negative_tets.vtu").string());
      write_bases_file(negative, (dir / "negative_tets.bases").string());
    }
    {
      SpaceMesh moved = mesh;
      size_t interior = 0;
      while (std::abs(moved.chart[interior][0]) > 0.9 || std::abs(moved.chart[interior][1]) > 0.9 ||
             std::abs(moved.chart[interior][2]) > 0.9)
        ++interior;
      moved.chart[interior] = {50, 50, 50};
      write_vtu(moved, (dir / "moved_chart_point.vtu").string());
      write_bases_file(moved, (dir / "moved_chart_point.bases").string());
    }
    {
      // One face of the box's boundary tagged as a second boundary: both are then open.
      SpaceMesh split = mesh;
      split.boundary_names.push_back("inner");
      split.boundary_faces.back().boundary_id = 1;
      write_vtu(split, (dir / "split_boundary.vtu").string());
    }

    // A 2D space-mesh (a flat disc) as a 2D .bases file, and that file with one byte flipped,
    // cut short, empty, and with a normal that is not unit: spacetrace's 2D commands read it, the
    // 3D ones refuse it by name.
    {
      Space2DOptions disc;
      disc.space = "flat";
      disc.max_edge = 0.5;
      write_bases_2d(generate_space_2d(disc), (dir / "disc2.bases2d").string());
      const std::string bases2d = read_file(dir / "disc2.bases2d");
      std::string flipped = bases2d;
      flipped[bases2d.size() / 2] = static_cast<char>(flipped[bases2d.size() / 2] ^ 0x10);
      write_file(dir / "flipped_byte.bases2d", flipped);
      write_file(dir / "truncated.bases2d", bases2d.substr(0, bases2d.size() - 100));
      write_file(dir / "empty.bases2d", "");
      // Vertex 1's normal (the disc's is (0, 0, 1); the smooth-surface records, 72 bytes a vertex,
      // end just before the checksum) made 1.5 long, under a fresh checksum.
      const size_t disc_vertices = read_bases_2d((dir / "disc2.bases2d").string()).embedding.size();
      std::string long_normal = bases2d;
      put_f64(long_normal, bases2d.size() - 8 - 72 * disc_vertices + 72 * 1 + 16, 1.5);
      reseal(long_normal);
      write_file(dir / "long_normal.bases2d", long_normal);
    }

    // Textures: noise, so that the files are large enough to cut (a PNG cut at 2000 bytes made
    // VTK's reader crash), a JPEG cut in half, and a text file named .png.
    RgbImage noise;
    noise.width = noise.height = 64;
    uint32_t state = 12345;
    for (int n = 0; n < 3 * 64 * 64; ++n) {
      state = state * 1664525u + 1013904223u;
      noise.pixels.push_back(static_cast<uint8_t>(state >> 24));
    }
    write_image(noise, (dir / "texture.png").string());
    write_image(noise, (dir / "texture.jpg").string());
    write_file(dir / "truncated_texture.png", read_file(dir / "texture.png").substr(0, 2000));
    const std::string jpeg = read_file(dir / "texture.jpg");
    write_file(dir / "truncated_texture.jpg", jpeg.substr(0, jpeg.size() / 2));
    write_file(dir / "not_an_image.png", "this is text, not a picture\n");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "make_bad_inputs: " << e.what() << "\n";
    return 1;
  }
}
