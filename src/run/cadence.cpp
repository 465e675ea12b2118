#include "mvpc_testbed/run/cadence.h"

#include "mvpc_testbed/check/check.h"

namespace mvpc::run {

Cadence::Cadence(double period) : period_(period) { MVPC_CHECK(period > 0.0); }

void Cadence::served(double now) {
  const double next = next_ + period_;
  next_ = next > now ? next : now + period_;
}

}  // namespace mvpc::run
