// Radio link model of the seed's section 2.2.4: Friis free-space received power at a
// reference distance, log-distance path loss beyond it, log-normal shadowing, thermal
// noise, outage probability through the Q-function, and the robust communication
// range eta_rd: the largest distance at which the outage probability stays at or
// below eta_eps. The planner only ever sees that one number, eta_d.
#pragma once

#include <string>

namespace mvpc::comm {

// Defaults: a low-power 2.4 GHz radio in a cluttered indoor lab, tuned so the robust
// range is a couple of metres (a few robot spacings on a 4.5 m arena).
struct RadioParameters {
  double tx_power_dbm = -30.0;        // P_t, transmit power
  double tx_gain_dbi = 0.0;           // G_t
  double rx_gain_dbi = 0.0;           // G_r
  double frequency_hz = 2.4e9;        // carrier; wavelength = c / f
  double system_loss_db = 0.0;        // L >= 0 dB, hardware losses in Friis
  double reference_distance_m = 1.0;  // d0, where Friis holds (far field)
  double path_loss_exponent = 3.5;    // alpha: 2 free space, 3-4 indoors
  double shadowing_std_db = 6.0;      // v, log-normal shadowing deviation
  double temperature_k = 290.0;       // T, receiver noise temperature
  double bandwidth_hz = 2.0e6;        // B
  double noise_figure_db = 10.0;      // F
  double snr_threshold_db = 10.0;     // gamma, SNR needed to decode
  double outage_threshold = 0.05;     // eta_eps, acceptable outage probability
};

// Empty when the parameters make sense, else "field: what is wrong".
std::string validate(const RadioParameters& p);

constexpr double kSpeedOfLight = 299792458.0;  // m/s
constexpr double kBoltzmann = 1.380649e-23;    // J/K

// Q(x) = P[N(0,1) > x] and its inverse (p in (0, 1)).
double qFunction(double x);
double inverseQFunction(double p);

// Friis (2.11): Pr(d) = Pt Gt Gr lambda^2 / ((4 pi d)^2 L), in dBm.
double friisReceivedPowerDbm(const RadioParameters& p, double distance_m);
// Mean link loss Pt - Pr in dB (2.13): Friis loss at d0 plus 10 alpha log10(d / d0).
double meanPathLossDb(const RadioParameters& p, double distance_m);
// Thermal noise floor kTB (W -> dBm) plus the noise figure F (2.19).
double noisePowerDbm(const RadioParameters& p);
// Mean SNR at distance d in dB: Pt - PL(d) - N.
double meanSnrDb(const RadioParameters& p, double distance_m);
// Outage (2.23): with shadowing X ~ N(0, v^2) dB, P[SNR < gamma] = Q((SNR(d) - gamma) / v).
double outageProbability(const RadioParameters& p, double distance_m);
// Robust range (2.26): the d with outageProbability(d) = eta_eps, in closed form
//   eta_rd = d0 * 10^((Pt - PL(d0) - N - gamma - v Qinv(eta_eps)) / (10 alpha)).
double robustRange(const RadioParameters& p);

}  // namespace mvpc::comm
