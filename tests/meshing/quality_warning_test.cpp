// A poor final R^4 quality is warned about, with the thresholds (issue 12, item 12).
#include <gtest/gtest.h>

#include "spacemesh/meshing/mesh_info.h"
#include "spacemesh/meshing/spaces.h"

namespace spacemesh {
namespace {

MeshInfo generated_info(const SpaceSpec& spec) {
  GenerateOptions options;
  options.quiet = true;
  options.run_checks = false;
  return mesh_info(generate_space(spec, options).mesh);
}

TEST(QualityWarning, ThresholdsAreStated) {
  MeshInfo info;
  info.tets = 10;
  info.worst_min_dihedral_deg = 5;
  info.worst_radius_edge = 3;
  EXPECT_EQ(r4_quality_warning(info), "");
  info.worst_min_dihedral_deg = 0.29;
  const std::string dihedral = r4_quality_warning(info);
  EXPECT_NE(dihedral.find("worst minimum dihedral 0.29 deg (warned below 1 deg)"),
            std::string::npos)
      << dihedral;
  info.worst_min_dihedral_deg = 5;
  info.worst_radius_edge = 2296;
  EXPECT_NE(r4_quality_warning(info).find("2.3e+03 (warned above 50)"), std::string::npos)
      << r4_quality_warning(info);
}

TEST(QualityWarning, SteepGraphIsWarnedDefaultBlackHoleIsNot) {
  SpaceSpec steep;
  steep.space = "expr";
  steep.w_expression = "2*tanh(x/0.05)";
  EXPECT_NE(r4_quality_warning(generated_info(steep)), "");
  SpaceSpec hole;
  hole.space = "blackhole";
  EXPECT_EQ(r4_quality_warning(generated_info(hole)), "");
}

}  // namespace
}  // namespace spacemesh
