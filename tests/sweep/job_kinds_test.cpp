// The job kinds' seed choices (sweep/job_kind.hpp), without solving.
#include "sweep/job_kind.hpp"

#include <gtest/gtest.h>

namespace cavopt {
namespace {

TEST(JobKinds, EveryModeTheCaseLayerAcceptsHasItsKind) {
  const JobKinds kinds;
  const ParamInfo* mode = FindCaseParameter("mode");
  ASSERT_NE(mode, nullptr);
  ASSERT_FALSE(mode->choices.empty());
  for (std::string_view m : mode->choices) {
    CaseSpec s;
    std::string why;
    ASSERT_TRUE(s.Set("mode", std::string(m), &why)) << why;
    EXPECT_EQ(kinds.For(s).Name(), m);
  }
}

SeedContext Context(std::set<int64_t> done, std::set<int64_t> failed) {
  SeedContext c;
  c.is_done = [done](int64_t id) { return done.count(id) > 0; };
  c.is_failed = [failed](int64_t id) { return failed.count(id) > 0; };
  return c;
}

TEST(OptimizeJobKind, WaitsForItsPlannedSeedAndStartsColdWhenItFails) {
  const JobKinds kinds;
  const CaseSpec spec;
  const JobKind& k = kinds.For(spec);
  EXPECT_TRUE(k.SeedsFromNeighbours());
  AttemptHistory h;
  std::optional<int64_t> seed = 99;
  EXPECT_TRUE(k.ChooseSeed(spec, h, Context({}, {}), &seed));  // planned cold
  EXPECT_FALSE(seed);
  h.planned_seed = 3;
  EXPECT_FALSE(k.ChooseSeed(spec, h, Context({}, {}), &seed));  // 3 still solving: wait
  EXPECT_TRUE(k.ChooseSeed(spec, h, Context({3}, {}), &seed));
  EXPECT_EQ(seed, 3);
  seed = 99;
  // 3 failed: cold, from the guess (a choice among other neighbours would
  // hang on which finished first; polishing tries them all later)
  EXPECT_TRUE(k.ChooseSeed(spec, h, Context({}, {3}), &seed));
  EXPECT_FALSE(seed);
}

TEST(GuidanceJobKind, TheMissionsFirstFlightSolvesThePlanTheOthersAdoptIt) {
  JobKinds kinds;
  std::string why;
  CaseSpec a, b, other;
  for (CaseSpec* s : {&a, &b, &other}) ASSERT_TRUE(s->Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(b.Set("density_offset", 0.05, &why));   // same mission, other flight
  ASSERT_TRUE(other.Set("nodes", int64_t{50}, &why)); // another plan
  JobKind& k = kinds.For(a);
  EXPECT_FALSE(k.SeedsFromNeighbours());
  k.OnQueued(11, a);  // plan order
  k.OnQueued(12, b);
  k.OnQueued(13, other);
  AttemptHistory ha, hb, ho;
  ha.job_id = 11;
  hb.job_id = 12;
  ho.job_id = 13;
  std::optional<int64_t> seed = 99;
  EXPECT_TRUE(k.ChooseSeed(a, ha, Context({}, {}), &seed));
  EXPECT_FALSE(seed);  // the mission's first flight solves the plan
  EXPECT_FALSE(k.ChooseSeed(b, hb, Context({}, {}), &seed));  // the others wait for it
  EXPECT_TRUE(k.ChooseSeed(other, ho, Context({}, {}), &seed));
  EXPECT_FALSE(seed);  // the first of its own mission
  k.OnDone(11, a);
  EXPECT_TRUE(k.ChooseSeed(b, hb, Context({11}, {}), &seed));
  EXPECT_EQ(seed, 11);
  k.OnDone(12, b);  // a later flight of the mission does not replace the first
  EXPECT_TRUE(k.ChooseSeed(b, hb, Context({11, 12}, {}), &seed));
  EXPECT_EQ(seed, 11);
  hb.tried.insert(11);  // the adopted plan failed once: the retry solves its own
  EXPECT_TRUE(k.ChooseSeed(b, hb, Context({11, 12}, {}), &seed));
  EXPECT_FALSE(seed);
}

TEST(GuidanceJobKind, AFailedFirstFlightLetsTheOthersSolveTheirOwn) {
  JobKinds kinds;
  std::string why;
  CaseSpec a, b;
  for (CaseSpec* s : {&a, &b}) ASSERT_TRUE(s->Set("mode", std::string("guidance"), &why));
  ASSERT_TRUE(b.Set("mass_offset", 0.01, &why));
  JobKind& k = kinds.For(a);
  k.OnQueued(1, a);
  k.OnQueued(2, b);
  AttemptHistory hb;
  hb.job_id = 2;
  std::optional<int64_t> seed;
  EXPECT_FALSE(k.ChooseSeed(b, hb, Context({}, {}), &seed));
  EXPECT_TRUE(k.ChooseSeed(b, hb, Context({}, {1}), &seed));
  EXPECT_FALSE(seed);
}

}  // namespace
}  // namespace cavopt
