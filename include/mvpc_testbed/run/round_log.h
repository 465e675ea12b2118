// What the planner's rounds did (planner_node's "round" status and end-of-run summary):
// the latest round, each robot's fallbacks (4.18) in a row and in all, and every round's
// time until the first round that found every robot at its goal.
#pragma once

#include <map>
#include <vector>

namespace mvpc::run {

class RoundLog {
 public:
  struct Round {
    long step = -1;  // -1: none yet
    double wall_ms = 0.0;
    int fallbacks = 0;
  };
  struct Streak {
    int robot_id = -1;
    int rounds = 0;  // 0: no robot is on its shifted plan
  };

  // A plan was published for `robot_id`; fallback: its shifted previous plan (4.18).
  void planPublished(int robot_id, bool fallback);
  // A round ended; all_at_goal: it left every robot at its goal. True once, for the first
  // such round: the run is done, roundTimes() is complete.
  bool roundDone(const Round& round, bool all_at_goal);

  const Round& last() const { return last_; }
  long fallbacks() const { return fallbacks_; }  // since the start
  // The robot on its shifted plan most rounds in a row now (the lowest id of a tie).
  Streak longestFallbackStreak() const;
  const std::vector<double>& roundTimes() const { return round_ms_; }  // ms
  bool done() const { return done_; }

 private:
  Round last_;
  long fallbacks_ = 0;
  std::map<int, int> in_a_row_;  // robot id -> its latest plans that were fallbacks
  std::vector<double> round_ms_;
  bool done_ = false;
};

}  // namespace mvpc::run
