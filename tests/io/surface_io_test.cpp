// OFF variants that other tools write are read: comment lines before the header (CGAL's
// writer), COFF and NOFF vertex lines, and polygons (split into triangles).
#include "spacemesh/io/surface_io.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "spacemesh/util/error.h"

namespace spacemesh {
namespace {

const std::string kData = SPACEMESH_IO_TEST_DATA;

// The volume the surface encloses (positive when its faces point outward), by the divergence
// theorem: it is 1 for the unit cube only if every face is there, triangulated and oriented.
double enclosed_volume(const TriangleSurface& s) {
  double six_volume = 0;
  for (const Tri& f : s.faces) {
    const Vec3 &a = s.vertices[f[0]], &b = s.vertices[f[1]], &c = s.vertices[f[2]];
    six_volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return six_volume / 6;
}

TEST(OffVariants, CubesWrittenByOtherToolsReadAsTheUnitCube) {
  for (const char* name :
       {"cube_comments.off", "cube_quads.off", "cube_coff.off", "cube_noff.off"}) {
    SCOPED_TRACE(name);
    TriangleSurface s;
    try {
      s = read_surface(kData + "/" + name);
    } catch (const Error& e) {
      FAIL() << e.what();
    }
    EXPECT_EQ(s.vertices.size(), 8u);
    EXPECT_EQ(s.faces.size(), 12u);
    EXPECT_NEAR(enclosed_volume(s), 1.0, 1e-12);
  }
}

TEST(OffVariants, AColourLineOfTheWrongLengthIsStillRefused) {
  try {
    read_surface(kData + "/coff_short_vertex.off");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "coff_short_vertex.off: malformed OFF file, line 4 ('1 0 0 255'): a vertex line "
                  "of COFF holds 3 coordinates and an RGB or RGBA colour, not 4 words"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace spacemesh
