#include "mvpc_testbed/health/stamp_check.h"

#include <cmath>
#include <cstdio>

namespace mvpc::health {

const char* toString(StampVerdict verdict) {
  switch (verdict) {
    case StampVerdict::kOk:
      return "ok";
    case StampVerdict::kFuture:
      return "in the future";
    case StampVerdict::kLate:
      return "late";
  }
  return "?";
}

StampVerdict StampCheck::check(double stamp, double now) {
  const double age = now - stamp;
  ++checked_;
  latest_age_ = age;
  if (age < -settings_.future_tolerance) {
    ++future_;
    last_future_ = {now, age};
    return StampVerdict::kFuture;
  }
  if (age > settings_.latency_budget) {
    ++late_;
    last_late_ = {now, age};
    return StampVerdict::kLate;
  }
  return StampVerdict::kOk;
}

StampReport StampCheck::report(double now) const {
  StampReport r;
  r.checked = checked_;
  r.future = future_;
  r.late = late_;
  r.latest_age = latest_age_;
  char text[160];
  if (recent(last_future_, now)) {
    std::snprintf(text, sizeof text,
                  "stamp %.3f s in the future (tolerance %.3f s): clocks not synchronised?",
                  -last_future_.age, settings_.future_tolerance);
    r.message = text;
  }
  if (recent(last_late_, now)) {
    std::snprintf(text, sizeof text, "stamp %.3f s old on arrival (budget %.3f s)", last_late_.age,
                  settings_.latency_budget);
    r.message += (r.message.empty() ? "" : "; ") + std::string(text);
  }
  if (!r.message.empty()) {
    r.level = Level::kWarn;
  } else if (checked_ == 0) {
    r.message = "no messages yet";
  } else {
    std::snprintf(text, sizeof text, "stamps ok (latest %.3f s old)", latest_age_);
    r.message = text;
  }
  return r;
}

}  // namespace mvpc::health
