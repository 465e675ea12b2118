// Health levels of the live system, as the nodes' diagnostics report them: a measured
// magnitude against two thresholds, the worst of several, and the peak of a magnitude over
// one diagnostic period. Pure logic; the nodes map Level onto diagnostic_msgs levels.
#pragma once

#include <optional>

namespace mvpc::health {

// The values are diagnostic_msgs/DiagnosticStatus's OK, WARN and ERROR.
enum class Level : int { kOk = 0, kWarn = 1, kError = 2 };
const char* toString(Level level);

// OK up to warn_above, WARN above it, ERROR above error_above (warn_above <= error_above).
// A value that is not a number is ERROR: whatever produced it is broken.
Level levelAbove(double value, double warn_above, double error_above);
// The mirror image, for margins: OK down to warn_below, WARN below it, ERROR below
// error_below (error_below <= warn_below); NaN is ERROR.
Level levelBelow(double value, double warn_below, double error_below);

Level worst(Level a, Level b);

// The largest magnitude added since the previous take(): a 1 Hz report of a 50 Hz error
// shows the worst moment of the second, not whichever sample came last.
class WindowPeak {
 public:
  void add(double value);
  // The peak |value| since the previous take (none when nothing was added); starts a new
  // window.
  std::optional<double> take();

 private:
  std::optional<double> peak_;
};

}  // namespace mvpc::health
