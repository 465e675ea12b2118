// The certified reference's lower bound (eval/reference.h) on two-robot crossings whose
// optimum is worked out by hand (reference_crossings.h), and the stored references' file.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "mvpc_testbed/eval/reference.h"
#include "reference_crossings.h"

using namespace mvpc;

// A bound above the hand optimum would mean the relaxation cut it (e.g. the sides of the
// region swapped): both listings, so the fast order is "j first" once and "i first" once.
TEST(ReferenceLowerBound, AsymmetricCrossingHasTheSoloOptimum) {
  for (const bool swapped : {false, true}) {
    const eval::ReferenceLowerBound b =
        eval::referenceLowerBound(test::asymmetricCrossing(swapped), 40);
    EXPECT_EQ(b.solo_steps, test::kSoloSteps);
    EXPECT_TRUE(b.proven);
    EXPECT_EQ(b.regions, 1);
    EXPECT_LE(b.time, test::kAsymmetricOptimum + 1e-9) << "swapped " << swapped;
    EXPECT_EQ(b.steps, test::kSoloSteps) << "swapped " << swapped;
  }
}

// The bound must see the crossing (above the solo bound) and stay below a feasible plan.
TEST(ReferenceLowerBound, SymmetricCrossingIsAboveTheSoloBound) {
  const eval::ReferenceLowerBound b = eval::referenceLowerBound(test::symmetricCrossing(), 40);
  EXPECT_EQ(b.solo_steps, test::kSoloSteps);
  EXPECT_TRUE(b.proven);
  EXPECT_GE(b.time, test::kSymmetricAtLeast);
  EXPECT_LE(b.time, test::kSymmetricAtMost);
}

// A horizon too short for any motion (15 steps, 22 needed): the bound is one step beyond it.
TEST(ReferenceLowerBound, InfeasibleHorizonBoundsBeyondIt) {
  const eval::ReferenceLowerBound b = eval::referenceLowerBound(test::symmetricCrossing(), 15);
  EXPECT_TRUE(b.proven);
  EXPECT_EQ(b.steps, 16);
}

TEST(StoredReferences, RoundTrip) {
  eval::StoredReference r;
  r.name = "x";
  r.robots = 4;
  r.n_conn = 1;
  r.lower = 40.0;
  r.upper = 50.0;
  r.upper_source = "plan";
  r.proven = true;
  r.horizon_steps = 50;
  eval::StoredReference none = r;
  none.name = "y";
  none.upper.reset();
  const std::string path = testing::TempDir() + "references_roundtrip.json";
  eval::writeReferences(path, {{"x", r}, {"y", none}}, eval::ReferenceSettings());
  const auto back = eval::readReferences(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back.at("x").lower, 40.0);
  EXPECT_DOUBLE_EQ(*back.at("x").upper, 50.0);
  EXPECT_DOUBLE_EQ(*back.at("x").gap(), 0.2);  // (50 - 40) / 50
  EXPECT_FALSE(back.at("y").upper.has_value());
  EXPECT_FALSE(back.at("y").gap().has_value());
  EXPECT_THROW(eval::readReferences(path), std::runtime_error);  // removed
}
