// A periodic output on a clock (sim_node's /clock, poses and camera frames, in sim s since
// the start): due at 0, then every period. A due instant served late is not caught up in
// a burst: when the next one has passed too, it falls one period after the late service.
#pragma once

namespace mvpc::run {

class Cadence {
 public:
  explicit Cadence(double period);  // s, > 0

  bool due(double now) const { return now >= next_; }
  // The output was made at `now` (due): the next due instant.
  void served(double now);
  double next() const { return next_; }

 private:
  double period_;
  double next_ = 0.0;
};

}  // namespace mvpc::run
