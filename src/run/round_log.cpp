#include "mvpc_testbed/run/round_log.h"

namespace mvpc::run {

void RoundLog::planPublished(int robot_id, bool fallback) {
  int& in_a_row = in_a_row_[robot_id];
  in_a_row = fallback ? in_a_row + 1 : 0;
  fallbacks_ += fallback ? 1 : 0;
}

bool RoundLog::roundDone(const Round& round, bool all_at_goal) {
  last_ = round;
  if (done_) return false;
  round_ms_.push_back(round.wall_ms);
  done_ = all_at_goal;
  return done_;
}

RoundLog::Streak RoundLog::longestFallbackStreak() const {
  Streak longest;
  for (const auto& [id, rounds] : in_a_row_)
    if (rounds > longest.rounds) longest = {id, rounds};
  return longest;
}

}  // namespace mvpc::run
