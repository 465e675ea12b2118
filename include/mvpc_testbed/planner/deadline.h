// A wall-clock budget's end, or none (PlannerOptions::deterministic: solves are then
// bounded by iteration and node counts alone).
#pragma once

#include <algorithm>
#include <chrono>
#include <limits>

namespace mvpc::planner {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  static Deadline none() { return Deadline(); }
  // `seconds` after `from`.
  static Deadline after(Clock::time_point from, double seconds) {
    Deadline d;
    d.limited_ = true;
    d.at_ = from + std::chrono::microseconds(static_cast<long>(seconds * 1e6));
    return d;
  }

  bool limited() const { return limited_; }
  bool passed() const { return limited_ && Clock::now() >= at_; }
  // s until the deadline (negative once passed); infinite without one.
  double secondsLeft() const {
    return limited_ ? std::chrono::duration<double>(at_ - Clock::now()).count()
                    : std::numeric_limits<double>::infinity();
  }

 private:
  Deadline() = default;
  bool limited_ = false;
  Clock::time_point at_{};
};

inline double millisecondsSince(Deadline::Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Deadline::Clock::now() - t0).count();
}

}  // namespace mvpc::planner
