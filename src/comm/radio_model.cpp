#include "mvpc_testbed/comm/radio_model.h"

#include <cmath>

#include "mvpc_testbed/check/check.h"

namespace mvpc::comm {

std::string validate(const RadioParameters& p) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(p.tx_power_dbm)) return "tx_power_dbm: must be a finite number";
  if (!finite(p.tx_gain_dbi)) return "tx_gain_dbi: must be a finite number";
  if (!finite(p.rx_gain_dbi)) return "rx_gain_dbi: must be a finite number";
  if (!(p.frequency_hz > 0.0) || !finite(p.frequency_hz)) return "frequency_hz: must be > 0";
  if (!(p.system_loss_db >= 0.0) || !finite(p.system_loss_db)) {
    return "system_loss_db: must be >= 0 (a loss)";
  }
  if (!(p.reference_distance_m > 0.0) || !finite(p.reference_distance_m)) {
    return "reference_distance_m: must be > 0";
  }
  if (!(p.path_loss_exponent > 0.0) || !finite(p.path_loss_exponent)) {
    return "path_loss_exponent: must be > 0";
  }
  if (!(p.shadowing_std_db >= 0.0) || !finite(p.shadowing_std_db)) {
    return "shadowing_std_db: must be >= 0";
  }
  if (!(p.temperature_k > 0.0) || !finite(p.temperature_k)) return "temperature_k: must be > 0";
  if (!(p.bandwidth_hz > 0.0) || !finite(p.bandwidth_hz)) return "bandwidth_hz: must be > 0";
  if (!(p.noise_figure_db >= 0.0) || !finite(p.noise_figure_db)) {
    return "noise_figure_db: must be >= 0";
  }
  if (!finite(p.snr_threshold_db)) return "snr_threshold_db: must be a finite number";
  if (!(p.outage_threshold > 0.0 && p.outage_threshold < 1.0)) {
    return "outage_threshold: must be in (0, 1)";
  }
  return {};
}

double qFunction(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

double inverseQFunction(double p) {
  MVPC_CHECK(p > 0.0 && p < 1.0);
  // Q is strictly decreasing: bisection to a tight bracket, then Newton polish.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (qFunction(mid) > p ? lo : hi) = mid;
  }
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {
    const double density = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
    if (density <= 0.0) break;
    x += (qFunction(x) - p) / density;  // dQ/dx = -density
  }
  return x;
}

double friisReceivedPowerDbm(const RadioParameters& p, double distance_m) {
  const double wavelength = kSpeedOfLight / p.frequency_hz;
  return p.tx_power_dbm + p.tx_gain_dbi + p.rx_gain_dbi +
         20.0 * std::log10(wavelength / (4.0 * M_PI * distance_m)) - p.system_loss_db;
}

double meanPathLossDb(const RadioParameters& p, double distance_m) {
  const double loss_d0 = p.tx_power_dbm - friisReceivedPowerDbm(p, p.reference_distance_m);
  return loss_d0 + 10.0 * p.path_loss_exponent * std::log10(distance_m / p.reference_distance_m);
}

double noisePowerDbm(const RadioParameters& p) {
  const double noise_watts = kBoltzmann * p.temperature_k * p.bandwidth_hz;
  return 10.0 * std::log10(noise_watts / 1e-3) + p.noise_figure_db;
}

double meanSnrDb(const RadioParameters& p, double distance_m) {
  return p.tx_power_dbm - meanPathLossDb(p, distance_m) - noisePowerDbm(p);
}

double outageProbability(const RadioParameters& p, double distance_m) {
  const double margin = meanSnrDb(p, distance_m) - p.snr_threshold_db;
  if (p.shadowing_std_db == 0.0) return margin >= 0.0 ? 0.0 : 1.0;
  return qFunction(margin / p.shadowing_std_db);
}

double robustRange(const RadioParameters& p) {
  const double margin_d0 = meanSnrDb(p, p.reference_distance_m) - p.snr_threshold_db -
                           p.shadowing_std_db * inverseQFunction(p.outage_threshold);
  return p.reference_distance_m * std::pow(10.0, margin_d0 / (10.0 * p.path_loss_exponent));
}

}  // namespace mvpc::comm
