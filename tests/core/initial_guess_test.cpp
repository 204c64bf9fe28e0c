// The program's own initial guess (core/initial_guess.hpp): a flyable
// trajectory shaped by NLopt, checked against what the solve needs of it.
#include "core/initial_guess.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cavopt {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(InitialGuess, NominalGuessLandsNearTheTargetOnTheNegativeBranch) {
  const CavParameters p = CavParameters::Nominal();
  const GuessResult g = GenerateInitialGuess(p, GuessOptions{});
  // Seen: 3.9 km from the target, 1510 m/s, gamma -23 deg, 600 evaluations.
  EXPECT_LT(g.miss_m, 10e3);
  EXPECT_NEAR(g.impact_speed, p.speed_f, 500.0);
  EXPECT_LT(g.impact_gamma, -10 * kDeg);  // diving, though not yet at -89.9 deg
  EXPECT_GT(g.impact_time, 300.0);
  EXPECT_LE(g.evaluations, GuessOptions{}.max_evaluations);
  // The trajectory is the propagation of its profile: it starts at the entry
  // state, ends on the ground, and its bank follows the profile's law.
  const SampledTrajectory& t = g.trajectory;
  const int n = static_cast<int>(t.times().size());
  ASSERT_GT(n, 10);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t.values()(0, i), p.r0(i), 1e-6);
    EXPECT_NEAR(t.values()(0, 3 + i), p.v0(i), 1e-6);
  }
  EXPECT_NEAR(t.values().row(n - 1).head<3>().norm(), p.model.re, 1.0);
  EXPECT_NEAR(t.times()(n - 1), g.impact_time, 1e-9);
  for (int i = 0; i < n; i += n / 10) {
    EXPECT_NEAR(t.values()(i, kAlpha), g.profile.alpha, 1e-12);  // held at alpha-hat
    EXPECT_NEAR(t.values()(i, kSigma), g.profile.Sigma(t.times()(i)), 1e-9);
    EXPECT_NEAR(t.values()(i, kStateDim + kUSigma), g.profile.SigmaRate(t.times()(i)), 1e-9);
  }
  EXPECT_NEAR(g.profile.alpha, p.model.AlphaHat(), 1e-4);
  // The negative branch (spec §11) ends banked negative.
  EXPECT_LT(g.profile.Sigma(g.impact_time), 0.0);
}

TEST(InitialGuess, ThePositiveBranchIsTheMirrorImage) {
  CavParameters pos = CavParameters::Nominal();
  pos.branch = BankBranch::kPositive;
  const GuessResult a = GenerateInitialGuess(CavParameters::Nominal(), GuessOptions{});
  const GuessResult b = GenerateInitialGuess(pos, GuessOptions{});
  EXPECT_NEAR(b.miss_m, a.miss_m, 1.0);
  EXPECT_NEAR(b.impact_time, a.impact_time, 1e-6);
  EXPECT_GT(b.profile.Sigma(b.impact_time), 0.0);
  const int n = static_cast<int>(a.trajectory.times().size());
  ASSERT_EQ(n, static_cast<int>(b.trajectory.times().size()));
  EXPECT_NEAR(b.trajectory.values()(n / 2, kZ), -a.trajectory.values()(n / 2, kZ), 1.0);
}

TEST(InitialGuess, OptionsCheckThemselves) {
  std::string why;
  EXPECT_TRUE(GuessOptions{}.IsValid(&why)) << why;
  GuessOptions o;
  o.step = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("step"), std::string::npos) << why;
}

// The named variants of the search's start (multi-start): each is a
// different start, and the one that found the k3 = 100 optimum on its alpha
// bound (issue 13) starts from lower banks and later switches.
TEST(InitialGuess, VariantsStartTheSearchElsewhere) {
  const auto& names = GuessVariantNames();
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names.front(), "guess");
  GuessOptions o;
  EXPECT_TRUE(ApplyGuessVariant("low_late", &o));
  EXPECT_EQ(o.bank_scale, 0.6);
  EXPECT_EQ(o.reversal_scale, 1.6);
  EXPECT_FALSE(ApplyGuessVariant("mirror", &o));  // the branch is not a variant
  EXPECT_EQ(o.bank_scale, 0.6);                   // untouched
  EXPECT_TRUE(ApplyGuessVariant("guess", &o));
  EXPECT_EQ(o.bank_scale, 1.0);
  std::string why;
  o.bank_scale = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("bank_scale"), std::string::npos) << why;
  // Another start, another shaped profile, still a flyable guess.
  const CavParameters p;
  GuessOptions a, b;
  ASSERT_TRUE(ApplyGuessVariant("low_late", &b));
  const GuessResult ga = GenerateInitialGuess(p, a), gb = GenerateInitialGuess(p, b);
  EXPECT_GT(std::abs(ga.profile.t2 - gb.profile.t2) + std::abs(ga.profile.sigma1 - gb.profile.sigma1), 1e-3);
  EXPECT_LT(gb.miss_m, 100e3);
}

}  // namespace
}  // namespace cavopt
