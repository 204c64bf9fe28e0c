#include "core/nlp_structure.hpp"

#include <gtest/gtest.h>

#include "core/cav_transcription.hpp"

namespace cavopt {
namespace {

class CavBlockStructure : public ::testing::TestWithParam<Mesh> {};

// Every variable and row in one block, and the Jacobian and Hessian couple a
// segment only with its separators and the border: what a structured KKT
// factorization relies on.
TEST_P(CavBlockStructure, PartitionsTheNlpAndMatchesItsPatterns) {
  const CavTranscription t(CavParameters::Nominal(), GetParam());
  const NlpBlockStructure b = t.BlockStructure();
  std::string why;
  EXPECT_TRUE(b.IsConsistent(t.NumVariables(), t.NumConstraints(), t.JacobianPattern(),
                             t.HessianPattern(), &why))
      << why;
  const Mesh& mesh = t.mesh();
  ASSERT_EQ(static_cast<int>(b.segments.size()), mesh.NumSegments());
  ASSERT_EQ(static_cast<int>(b.separators.size()), mesh.NumSegments() - 1);
  EXPECT_EQ(b.border.variables, std::vector<int>{t.TfIndex()});
  EXPECT_EQ(b.border.rows, (std::vector<int>{t.HeatRow(), t.GammaRow()}));
  for (int s = 0; s < mesh.NumSegments(); ++s) {
    // Nodes a segment owns: its own minus those shared with its neighbours.
    const int owned = mesh.Degree(s) + 1 - (s > 0) - (s + 1 < mesh.NumSegments());
    const int zero_modes = mesh.zero_mode() ? kStateDim : 0;
    EXPECT_EQ(static_cast<int>(b.segments[s].variables.size()), kNodeDim * owned + zero_modes)
        << "segment " << s;
    EXPECT_EQ(static_cast<int>(b.segments[s].rows.size()),
              kStateDim * (mesh.Degree(s) + 1) + kNumPath * owned)
        << "segment " << s;
  }
  for (const NlpBlockStructure::Block& sep : b.separators) {
    EXPECT_EQ(static_cast<int>(sep.variables.size()), kNodeDim);
    EXPECT_EQ(static_cast<int>(sep.rows.size()), kNumPath);
  }
}

INSTANTIATE_TEST_SUITE_P(Meshes, CavBlockStructure,
                         ::testing::Values(Mesh::Single(6), Mesh::Uniform(3, 16, true),
                                           Mesh({0.0, 0.2, 0.25, 1.0}, {4, 1, 7}, true),
                                           Mesh({0.0, 0.5, 1.0}, {3, 5}, false)));

// The check fails where the structure is wrong: a variable in two blocks, a
// row in none, and a segment's variable moved to a segment its rows do not
// neighbour (the Jacobian then couples blocks the structure keeps apart).
TEST(NlpBlockStructure, IsConsistentRejectsWrongStructures) {
  const CavTranscription t(CavParameters::Nominal(), Mesh::Uniform(4, 21, true));
  const NlpBlockStructure good = t.BlockStructure();
  auto consistent = [&](const NlpBlockStructure& b, std::string* why) {
    return b.IsConsistent(t.NumVariables(), t.NumConstraints(), t.JacobianPattern(),
                          t.HessianPattern(), why);
  };
  std::string why;
  ASSERT_TRUE(consistent(good, &why)) << why;

  NlpBlockStructure twice = good;
  twice.border.variables.push_back(good.segments[0].variables[0]);
  EXPECT_FALSE(consistent(twice, &why));
  EXPECT_NE(why.find("in two blocks"), std::string::npos) << why;

  NlpBlockStructure missing = good;
  missing.border.rows.pop_back();
  EXPECT_FALSE(consistent(missing, &why));
  EXPECT_NE(why.find("in no block"), std::string::npos) << why;

  NlpBlockStructure moved = good;
  const int v = moved.segments[0].variables.front();  // the entry node's x
  moved.segments[0].variables.erase(moved.segments[0].variables.begin());
  moved.segments[3].variables.insert(moved.segments[3].variables.begin(), v);
  EXPECT_FALSE(consistent(moved, &why));
  EXPECT_NE(why.find("couples blocks"), std::string::npos) << why;
}

}  // namespace
}  // namespace cavopt
