// The run protocol without a roscore: times are simulated milliseconds on one clock,
// dt = 1 s unless said; the expected values are worked out by hand in the comments.
#include "mvpc_testbed/run/run_coordinator.h"

#include <gtest/gtest.h>

#include <vector>

using mvpc::run::Arming;
using mvpc::run::RobotFix;
using mvpc::run::RunCoordinator;
using mvpc::run::RunSettings;
using mvpc::run::StartDecision;
using mvpc::run::WaitDecision;
using Kind = StartDecision::Kind;
using Wait = WaitDecision::Kind;

namespace {

double ms(long milliseconds) { return static_cast<double>(milliseconds) / 1000.0; }

RunSettings settings(bool auto_start = false, int own_robot = -1) {
  RunSettings s;
  s.dt = 1.0;
  s.auto_start = auto_start;
  s.pose_timeout = 0.5;
  s.start_tolerance = 0.10;
  s.wait_budget = 0.6;
  s.own_robot = own_robot;
  return s;
}

// Three robots seen at `stamp`, each `from_start` from its start and `off_path` from its
// path.
std::vector<RobotFix> fleet(double stamp, double from_start = 0.02, double off_path = 0.01) {
  std::vector<RobotFix> robots;
  for (int id : {1, 2, 3}) robots.push_back({id, stamp, from_start, off_path});
  return robots;
}

}  // namespace

TEST(RunArming, WaitsForAPoseOfEveryRobotNamingTheFirstMissing) {
  const RunCoordinator run(settings());
  std::vector<RobotFix> robots = fleet(ms(9900));
  robots[1].stamp.reset();  // robot 2 never seen
  robots[2].stamp.reset();
  const Arming arming = run.arming(ms(10000), std::nullopt, robots);
  EXPECT_FALSE(arming.armed);
  EXPECT_EQ(arming.waiting_for, "a fresh pose of robot 2");
}

TEST(RunArming, APoseOlderThanThePoseTimeoutIsStale) {
  const RunCoordinator run(settings());
  std::vector<RobotFix> robots = fleet(ms(9900));
  robots[2].stamp = ms(9400);  // 600 ms old at 10 s: beyond 500 ms
  EXPECT_EQ(run.arming(ms(10000), std::nullopt, robots).waiting_for, "a fresh pose of robot 3");
  robots[2].stamp = ms(9500);  // exactly 500 ms old: still fresh
  EXPECT_TRUE(run.arming(ms(10000), std::nullopt, robots).armed);
}

TEST(RunArming, ARobotOffItsStartIsNamedWithItsDistance) {
  const RunCoordinator run(settings());
  std::vector<RobotFix> robots = fleet(ms(9900));
  robots[0].from_start = 0.25;
  const Arming arming = run.arming(ms(10000), std::nullopt, robots);
  EXPECT_FALSE(arming.armed);
  EXPECT_EQ(arming.waiting_for, "robot 1 at its start (0.25 m away, tolerance 0.1 m)");
  robots[0].from_start = 0.10;  // on the tolerance: ready
  EXPECT_TRUE(run.arming(ms(10000), std::nullopt, robots).armed);
}

TEST(RunStart, WaitsForStartOnceArmedThenStartsWithEpochOneStepLater) {
  RunCoordinator run(settings());
  std::vector<RobotFix> robots = fleet(ms(12000));
  robots[1].from_start = 0.3;
  run.requestStart();  // /start before the robots are ready: the start waits for arming
  EXPECT_EQ(run.tryStart(ms(12100), std::nullopt, robots).kind, Kind::kNotArmed);
  EXPECT_FALSE(run.started());

  RunCoordinator on_request(settings());
  robots[1].from_start = 0.05;
  const StartDecision armed = on_request.tryStart(ms(12100), std::nullopt, robots);
  EXPECT_EQ(armed.kind, Kind::kAwaitingStart);
  EXPECT_FALSE(armed.arming.resume);
  EXPECT_FALSE(on_request.started());
  on_request.requestStart();
  const StartDecision start = on_request.tryStart(ms(12345), std::nullopt, robots);
  EXPECT_EQ(start.kind, Kind::kStart);
  EXPECT_FALSE(start.arming.resume);
  EXPECT_DOUBLE_EQ(start.epoch, ms(13345));  // t0 = start + dt
  EXPECT_DOUBLE_EQ(on_request.epoch(), ms(13345));
  // Started: later ticks and a second /start change nothing.
  on_request.requestStart();
  EXPECT_EQ(on_request.tryStart(ms(12445), std::nullopt, robots).kind, Kind::kRunning);
  EXPECT_DOUBLE_EQ(on_request.epoch(), ms(13345));
  // The request that came early starts the first run as soon as it is armed.
  EXPECT_EQ(run.tryStart(ms(12200), std::nullopt, robots).kind, Kind::kStart);
  EXPECT_DOUBLE_EQ(run.epoch(), ms(13200));
}

TEST(RunStart, AutoStartStartsAsSoonAsArmed) {
  RunCoordinator run(settings(/*auto_start=*/true));
  std::vector<RobotFix> robots = fleet(ms(4990));
  robots[2].stamp.reset();
  EXPECT_EQ(run.tryStart(ms(5000), std::nullopt, robots).kind, Kind::kNotArmed);
  robots[2].stamp = ms(5050);
  const StartDecision start = run.tryStart(ms(5100), std::nullopt, robots);
  EXPECT_EQ(start.kind, Kind::kStart);
  EXPECT_DOUBLE_EQ(start.epoch, ms(6100));
}

TEST(RunStart, EpochSetsWhenEveryStepTakesEffectAndIsPlanned) {
  RunCoordinator run(settings(true));
  RunSettings half = settings(true);
  half.dt = 0.5;
  RunCoordinator fast(half);
  ASSERT_EQ(run.tryStart(ms(12345), std::nullopt, fleet(ms(12300))).kind, Kind::kStart);
  ASSERT_EQ(fast.tryStart(ms(2000), std::nullopt, fleet(ms(1990))).kind, Kind::kStart);
  EXPECT_DOUBLE_EQ(run.stepTime(0), ms(13345));
  EXPECT_DOUBLE_EQ(run.stepTime(3), ms(16345));   // t0 + 3 dt
  EXPECT_DOUBLE_EQ(run.roundTime(3), ms(15345));  // computed from t0 + 2 dt
  EXPECT_DOUBLE_EQ(run.roundTime(0), ms(12345));  // step 0: at the start
  EXPECT_DOUBLE_EQ(fast.epoch(), ms(2500));
  EXPECT_DOUBLE_EQ(fast.stepTime(4), ms(4500));
}

TEST(RunResume, AStoredEpochInThePastWithRobotsOnTheirPathsResumesIt) {
  RunCoordinator run(settings(true));
  // Restarted at 113.4 s in a run of epoch 100 s: the robots are 2 m along their paths,
  // 3 cm off them.
  const std::vector<RobotFix> robots = fleet(ms(113350), 2.0, 0.03);
  const StartDecision start = run.tryStart(ms(113400), ms(100000), robots);
  EXPECT_EQ(start.kind, Kind::kStart);
  EXPECT_TRUE(start.arming.resume);
  EXPECT_DOUBLE_EQ(start.epoch, ms(100000));
  // Step 13 takes effect at 113 s (passed), step 14 at 114 s: the next one ahead.
  EXPECT_EQ(run.stepToPlan(ms(113400)), 14);
  EXPECT_DOUBLE_EQ(run.nextRoundTime(), ms(114000));
}

TEST(RunResume, ResumingArmsOnThePathNotAtTheStart) {
  RunCoordinator run(settings());
  std::vector<RobotFix> robots = fleet(ms(113350), 2.0, 0.03);
  robots[1].off_path = 0.2;
  const StartDecision off = run.tryStart(ms(113400), ms(100000), robots);
  EXPECT_EQ(off.kind, Kind::kNotArmed);
  EXPECT_EQ(off.arming.waiting_for, "robot 2 on its path (0.2 m away, tolerance 0.1 m)");
  robots[1].off_path = 0.04;
  const StartDecision armed = run.tryStart(ms(113400), ms(100000), robots);
  EXPECT_EQ(armed.kind, Kind::kAwaitingStart);  // without auto_start a resume waits too
  EXPECT_TRUE(armed.arming.resume);
}

TEST(RunResume, AStoredEpochIsANewRunWhenEveryRobotIsAtItsStartOrTheEpochIsAhead) {
  // Every robot back at its start: a new run, with a new epoch.
  RunCoordinator again(settings(true));
  const StartDecision fresh = again.tryStart(ms(200000), ms(100000), fleet(ms(199950)));
  EXPECT_EQ(fresh.kind, Kind::kStart);
  EXPECT_FALSE(fresh.arming.resume);
  EXPECT_DOUBLE_EQ(fresh.epoch, ms(201000));
  // One robot along its path is enough to resume.
  RunCoordinator resumed(settings(true));
  std::vector<RobotFix> robots = fleet(ms(199950));
  robots[2].from_start = 0.5;
  EXPECT_TRUE(resumed.tryStart(ms(200000), ms(100000), robots).arming.resume);
  // An epoch not yet passed is no run under way: the robots must be at their starts.
  RunCoordinator ahead(settings(true));
  const StartDecision not_begun = ahead.tryStart(ms(200000), ms(200500), robots);
  EXPECT_EQ(not_begun.kind, Kind::kNotArmed);
  EXPECT_EQ(not_begun.arming.waiting_for, "robot 3 at its start (0.5 m away, tolerance 0.1 m)");
}

TEST(RunJoin, ANodeJoinsTheLeadersEpochOnce) {
  RunCoordinator run(settings(false, 2));
  EXPECT_FALSE(run.join(0.0));  // a zero epoch: none yet
  EXPECT_FALSE(run.started());
  EXPECT_TRUE(run.join(ms(50000)));
  EXPECT_FALSE(run.join(ms(60000)));  // a second epoch (latched again) changes nothing
  EXPECT_DOUBLE_EQ(run.epoch(), ms(50000));
  // Joined at 55.2 s: step 5 took effect at 55 s, step 6 is the next ahead.
  EXPECT_EQ(run.stepToPlan(ms(55200)), 6);
}

TEST(RunSteps, TheFirstStepIsZeroAtTheStartAndRoundsFollowInPhase) {
  RunCoordinator run(settings(true));
  ASSERT_EQ(run.tryStart(ms(12345), std::nullopt, fleet(ms(12300))).kind, Kind::kStart);
  EXPECT_EQ(run.stepToPlan(ms(12345)), 0);
  EXPECT_DOUBLE_EQ(run.nextRoundTime(), ms(13345));  // step 1's round: when step 0 starts
  EXPECT_EQ(run.stepToPlan(ms(13347)), 1);           // its timer, 2 ms after
  EXPECT_DOUBLE_EQ(run.nextRoundTime(), ms(14345));
  // A timer that fires on the instant, rounded a hair before it, still starts step 2.
  EXPECT_EQ(run.stepToPlan(ms(14345) - 1e-7), 2);
  EXPECT_EQ(run.stepToPlan(ms(15345)), 3);
}

TEST(RunSteps, AJoiningNodeHearingTheEpochAtTheStartPlansStepZero) {
  RunCoordinator run(settings(false, 3));
  ASSERT_TRUE(run.join(ms(13345)));
  EXPECT_EQ(run.stepToPlan(ms(12348)), 0);  // 3 ms after the leader started
}

TEST(RunSteps, ALateTimerPlansTheRoundUnderWayNeverAStepAlreadyInForce) {
  RunCoordinator run(settings(true));
  ASSERT_EQ(run.tryStart(ms(12345), std::nullopt, fleet(ms(12300))).kind, Kind::kStart);
  EXPECT_EQ(run.stepToPlan(ms(12345)), 0);
  EXPECT_EQ(run.stepToPlan(ms(13345)), 1);
  // Step 2's round was due at 14.345 s; the timer fires at 14.945 s (600 ms late): still
  // step 2, which takes effect at 15.345 s.
  EXPECT_EQ(run.stepToPlan(ms(14945)), 2);
  // Step 3's round was due at 15.345 s; the timer fires 1.3 s late, at 16.645 s: step 3
  // took effect at 16.345 s, so the round under way is step 4's (begun at 16.345 s).
  EXPECT_EQ(run.stepToPlan(ms(16645)), 4);
  EXPECT_DOUBLE_EQ(run.nextRoundTime(), ms(17345));
  // Called again in the same round: the next step, never step 4 twice.
  EXPECT_EQ(run.stepToPlan(ms(16700)), 5);
}

// Distributed, robot 3 in the order 1, 2, 3, 4 (epoch 100 s, so step 5's round begins at
// 104 s and its deadline is 104 s + 0.6 x 1 s).
class RunWait : public ::testing::Test {
 protected:
  RunWait() : run(settings(false, 3)) { run.join(ms(100000)); }
  RunCoordinator run;
  const std::vector<int> order{1, 2, 3, 4};
};

TEST_F(RunWait, PredecessorsPlansInTimeLetTheOwnRobotPlan) {
  EXPECT_EQ(run.poll(ms(104000)).kind, Wait::kNone);  // no step waits yet
  EXPECT_EQ(run.openWait(5, order, ms(104000)).kind, Wait::kNone);
  EXPECT_DOUBLE_EQ(*run.deadline(), ms(104600));
  WaitDecision d = run.poll(ms(104000));
  EXPECT_EQ(d.kind, Wait::kWait);
  EXPECT_EQ(d.missing, (std::vector<int>{1, 2}));
  run.planReceived(4, 5);  // a successor's plan does not count
  run.planReceived(1, 5);
  d = run.poll(ms(104200));
  EXPECT_EQ(d.kind, Wait::kWait);
  EXPECT_EQ(d.missing, (std::vector<int>{2}));
  run.planReceived(2, 5);
  d = run.poll(ms(104350));
  EXPECT_EQ(d.kind, Wait::kPlan);
  EXPECT_EQ(d.step, 5);
  EXPECT_TRUE(d.missing.empty());
  EXPECT_EQ(run.poll(ms(104600)).kind, Wait::kNone);  // closed: the deadline finds nothing
  EXPECT_FALSE(run.deadline().has_value());
}

TEST_F(RunWait, ALatePredecessorMakesTheOwnRobotFallBackAtTheDeadline) {
  run.openWait(5, order, ms(104000));
  run.planReceived(1, 5);
  run.planReceived(2, 4);  // robot 2's plan of the step before: not the one awaited
  EXPECT_EQ(run.poll(ms(104599)).kind, Wait::kWait);  // 1 ms before the deadline
  const WaitDecision d = run.poll(ms(104600));
  EXPECT_EQ(d.kind, Wait::kFallBack);
  EXPECT_EQ(d.step, 5);
  EXPECT_EQ(d.missing, (std::vector<int>{2}));
  EXPECT_EQ(d.reason, "earlier robots' plans late");
  // Robot 2's plan for step 5 arriving after the fallback changes nothing.
  run.planReceived(2, 5);
  EXPECT_EQ(run.poll(ms(104700)).kind, Wait::kNone);
}

TEST_F(RunWait, PlansArrivedBeforeTheRoundBeganCount) {
  run.planReceived(1, 5);
  run.planReceived(2, 5);
  run.openWait(5, order, ms(104000));
  EXPECT_EQ(run.poll(ms(104001)).kind, Wait::kPlan);
}

TEST_F(RunWait, TheFirstRobotInTheOrderPlansAtOnce) {
  // The order changes between steps (a random order): robot 3 first at step 6.
  run.openWait(6, {3, 1, 4, 2}, ms(105000));
  EXPECT_EQ(run.poll(ms(105000)).kind, Wait::kPlan);
  // At step 7 robot 3 comes after 4 and 1.
  run.openWait(7, {4, 1, 3, 2}, ms(106000));
  EXPECT_EQ(run.poll(ms(106000)).missing, (std::vector<int>{4, 1}));
}

TEST_F(RunWait, ANewRoundWhileAStepWaitsMakesThatStepFallBack) {
  run.openWait(5, order, ms(104000));
  run.planReceived(2, 5);
  // Step 6's round begins at 105 s (say the deadline timer of step 5 never ran).
  const WaitDecision superseded = run.openWait(6, order, ms(105000));
  EXPECT_EQ(superseded.kind, Wait::kFallBack);
  EXPECT_EQ(superseded.step, 5);
  EXPECT_EQ(superseded.missing, (std::vector<int>{1}));
  EXPECT_EQ(superseded.reason, "still waiting for step 5");
  // Now step 6 waits, with its own deadline.
  EXPECT_DOUBLE_EQ(*run.deadline(), ms(105600));
  const WaitDecision d = run.poll(ms(105100));
  EXPECT_EQ(d.kind, Wait::kWait);
  EXPECT_EQ(d.step, 6);
  EXPECT_EQ(d.missing, (std::vector<int>{1, 2}));
}
