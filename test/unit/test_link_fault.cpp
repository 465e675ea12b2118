#include "mvpc_testbed/sim/link_fault.h"

#include <gtest/gtest.h>

#include <cmath>

using mvpc::sim::LinkFault;
using mvpc::sim::LinkFaultSettings;

// Without loss or jitter every message arrives exactly `latency` later, in order.
TEST(LinkFault, DelaysEveryMessageByTheLatency) {
  LinkFaultSettings s;
  s.latency = 0.2;
  s.loss = 0.0;
  LinkFault<int> link(s);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(link.send(i, 0.1 * i));
  EXPECT_TRUE(link.deliver(0.19).empty());
  EXPECT_EQ(link.deliver(0.2), std::vector<int>{0});
  EXPECT_EQ(link.deliver(0.45), (std::vector<int>{1, 2}));
  EXPECT_EQ(link.deliver(10.0), (std::vector<int>{3, 4}));
  EXPECT_EQ(link.inFlight(), 0u);
}

// Jitter delays messages within [latency, latency + jitter] and never reorders them.
TEST(LinkFault, JitterNeverReorders) {
  LinkFaultSettings s;
  s.latency = 0.05;
  s.jitter = 0.5;  // far more than the 10 ms between messages
  s.loss = 0.0;
  LinkFault<int> link(s);
  std::vector<int> delivered;
  for (int i = 0; i < 1000; ++i) {
    link.send(i, 0.01 * i);
    for (int m : link.deliver(0.01 * i)) delivered.push_back(m);
    // Nothing arrives sooner than the latency.
    if (!delivered.empty()) {
      EXPECT_LE(0.01 * delivered.back() + 0.05, 0.01 * i + 1e-12);
    }
  }
  for (int m : link.deliver(100.0)) delivered.push_back(m);
  ASSERT_EQ(delivered.size(), 1000u);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(delivered[i], i);
}

// The lost fraction matches the probability (binomial: 20000 draws at 0.3 give a standard
// deviation of 0.0032), and the same seed loses the same messages.
TEST(LinkFault, LosesTheConfiguredFraction) {
  LinkFaultSettings s;
  s.latency = 0.0;
  s.loss = 0.3;
  s.seed = 7;
  LinkFault<int> a(s), b(s);
  int lost = 0;
  for (int i = 0; i < 20000; ++i) {
    const bool sent = a.send(i, 0.0);
    EXPECT_EQ(b.send(i, 0.0), sent) << i;
    lost += sent ? 0 : 1;
  }
  EXPECT_NEAR(lost / 20000.0, 0.3, 0.015);
  EXPECT_EQ(a.deliver(0.0).size(), static_cast<std::size_t>(20000 - lost));
}
