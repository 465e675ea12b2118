#include "mvpc_testbed/health/level.h"

#include <algorithm>
#include <cmath>

#include "mvpc_testbed/check/check.h"

namespace mvpc::health {

const char* toString(Level level) {
  switch (level) {
    case Level::kOk:
      return "OK";
    case Level::kWarn:
      return "WARN";
    case Level::kError:
      return "ERROR";
  }
  return "?";
}

Level levelAbove(double value, double warn_above, double error_above) {
  MVPC_CHECK(warn_above <= error_above);
  if (std::isnan(value) || value > error_above) return Level::kError;
  return value > warn_above ? Level::kWarn : Level::kOk;
}

Level levelBelow(double value, double warn_below, double error_below) {
  MVPC_CHECK(error_below <= warn_below);
  if (std::isnan(value) || value < error_below) return Level::kError;
  return value < warn_below ? Level::kWarn : Level::kOk;
}

Level worst(Level a, Level b) { return std::max(a, b); }

void WindowPeak::add(double value) {
  const double magnitude = std::abs(value);
  // A NaN replaces any peak and is kept: whatever produced it is broken.
  if (!peak_ || std::isnan(magnitude) || magnitude > *peak_) peak_ = magnitude;
}

std::optional<double> WindowPeak::take() {
  std::optional<double> peak;
  peak.swap(peak_);
  return peak;
}

}  // namespace mvpc::health
