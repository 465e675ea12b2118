// The full reference (eval/reference_run.h): the hand-worked crossings bracketed by its
// bounds, and the stored suite references recomputed on two small instances; on the
// crossing whose order matters, the joint round finds the hand optimum and the sequential
// round with the wrong fixed order is late by the hand amount (issue 16).
#include <gtest/gtest.h>

#include <string>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/eval/reference_run.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "reference_crossings.h"

using namespace mvpc;

// lower <= the hand optimum <= upper (the upper bound: an audited planner run).
TEST(Reference, BracketsTheHandWorkedCrossings) {
  eval::ReferenceRunSettings settings;
  settings.random_orders = 0;
  for (const bool swapped : {false, true}) {
    const eval::StoredReference r =
        eval::computeReference(test::asymmetricCrossing(swapped), "asymmetric", settings);
    ASSERT_TRUE(r.upper.has_value());
    EXPECT_LE(r.lower, test::kAsymmetricOptimum + 1e-9);
    EXPECT_GE(*r.upper, test::kAsymmetricOptimum - 1e-9);
  }
  const eval::StoredReference r =
      eval::computeReference(test::symmetricCrossing(), "symmetric", settings);
  ASSERT_TRUE(r.upper.has_value());
  EXPECT_GE(r.lower, test::kSymmetricAtLeast);
  EXPECT_LE(r.lower, test::kSymmetricAtMost);
  EXPECT_GE(*r.upper, test::kSymmetricAtLeast);  // no plan beats the hand lower bound
}

namespace {

// The audited completion time of an offline run; fails the test on any violation.
double auditedCompletion(const scenario::Scenario& sc, planner::RoundKind round) {
  planner::PlannerOptions options;
  options.round = round;
  options.deterministic = true;
  const planner::OfflineRun run = planner::runOffline(sc, options, 100);
  EXPECT_TRUE(run.finished);
  const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_TRUE(audit.all_arrived);
  EXPECT_EQ(eval::totalViolations(audit), 0);
  return audit.completion_time;
}

}  // namespace

// reference_crossings.h's orderCrossing: 32 s with the long path first, 35 s the other way.
TEST(OrderCrossing, JointFindsTheHandOptimumAndTheWrongOrderCostsTheHandDelay) {
  for (const bool long_first : {true, false}) {
    SCOPED_TRACE(long_first ? "robot 1 first" : "robot 2 first");
    const scenario::Scenario sc = test::orderCrossing(long_first);
    // The joint round has no order to get wrong: the hand optimum either way.
    EXPECT_DOUBLE_EQ(auditedCompletion(sc, planner::RoundKind::kJoint), test::kOrderOptimum);
    EXPECT_DOUBLE_EQ(auditedCompletion(sc, planner::RoundKind::kSequential),
                     long_first ? test::kOrderOptimum : test::kWrongOrderCompletion);
  }
  eval::ReferenceRunSettings settings;
  settings.random_orders = 0;
  const eval::StoredReference r =
      eval::computeReference(test::orderCrossing(false), "order_crossing", settings);
  ASSERT_TRUE(r.upper.has_value());
  EXPECT_LE(r.lower, test::kOrderOptimum + 1e-9);
  EXPECT_GE(*r.upper, test::kOrderOptimum - 1e-9);
}

// The stored references of two four-robot instances, recomputed with the default settings
// they were computed with: the planner runs are deterministic, so the upper bound is the
// same; a MILP that closed in both gives the same lower bound; and the bounds bracket.
TEST(Reference, StoredSuiteReferencesRecompute) {
  const std::string dir = std::string(MVPC_SOURCE_DIR) + "/config/scenarios/suite/";
  const auto stored = eval::readReferences(dir + "references.json");
  for (const std::string name : {"01_row_shuffle_n4_c1", "13_circle_n4_c1"}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(stored.count(name), 1u);
    const eval::StoredReference& s = stored.at(name);
    const eval::StoredReference r =
        eval::computeReference(scenario::loadScenario(dir + name + ".yaml"), name);
    ASSERT_TRUE(s.upper.has_value() && r.upper.has_value());
    EXPECT_DOUBLE_EQ(*r.upper, *s.upper);
    EXPECT_EQ(r.horizon_steps, s.horizon_steps);
    if (s.proven && r.proven) {
      EXPECT_DOUBLE_EQ(r.lower, s.lower);
    }
    EXPECT_LE(r.lower, *s.upper);
    EXPECT_LE(s.lower, *r.upper);
    EXPECT_GE(r.lower, r.solo);
  }
}
