// A degraded network link for fault injection: each message is delayed by a latency
// (plus uniform jitter) and lost with a probability. Delivery keeps the order messages
// were sent in, as ROS's TCP transport does: jitter delays a message, never overtakes one.
// Pure logic, templated on the message: the caller passes every time (seconds).
#pragma once

#include <algorithm>
#include <deque>
#include <random>
#include <utility>
#include <vector>

namespace mvpc::sim {

struct LinkFaultSettings {
  double latency = 0.1;  // s, added to every message
  double jitter = 0.0;   // s, uniform extra delay in [0, jitter]
  double loss = 0.1;     // probability that a message is never delivered, in [0, 1)
  unsigned seed = 1;     // the same seed loses the same messages
};

template <typename Message>
class LinkFault {
 public:
  explicit LinkFault(const LinkFaultSettings& settings)
      : settings_(settings), random_(settings.seed) {}

  // A message sent at `now`: queued for delivery, or lost (false).
  bool send(Message message, double now) {
    if (uniform_(random_) < settings_.loss) return false;
    double due = now + settings_.latency + settings_.jitter * uniform_(random_);
    if (!queue_.empty()) due = std::max(due, queue_.back().first);  // no overtaking
    queue_.emplace_back(due, std::move(message));
    return true;
  }

  // The messages due by `now`, oldest first; they leave the queue.
  std::vector<Message> deliver(double now) {
    std::vector<Message> due;
    while (!queue_.empty() && queue_.front().first <= now) {
      due.push_back(std::move(queue_.front().second));
      queue_.pop_front();
    }
    return due;
  }

  std::size_t inFlight() const { return queue_.size(); }

 private:
  LinkFaultSettings settings_;
  std::mt19937 random_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::deque<std::pair<double, Message>> queue_;
};

}  // namespace mvpc::sim
