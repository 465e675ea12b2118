// Radio model against values worked out by hand (calculator arithmetic in the comments).
#include <gtest/gtest.h>

#include <cmath>

#include "mvpc_testbed/comm/radio_model.h"

using namespace mvpc::comm;

// Q-function at tabulated points of the standard normal.
TEST(RadioModel, QFunctionTable) {
  EXPECT_NEAR(qFunction(0.0), 0.5, 1e-15);
  EXPECT_NEAR(qFunction(1.0), 0.158655253931457, 1e-12);
  EXPECT_NEAR(qFunction(1.6448536269514722), 0.05, 1e-12);
  EXPECT_NEAR(qFunction(-1.0), 1.0 - 0.158655253931457, 1e-12);
  EXPECT_NEAR(inverseQFunction(0.05), 1.6448536269514722, 1e-9);
  EXPECT_NEAR(inverseQFunction(0.01), 2.3263478740408408, 1e-9);
  EXPECT_NEAR(inverseQFunction(0.5), 0.0, 1e-9);
  EXPECT_NEAR(inverseQFunction(0.9), -1.2815515655446004, 1e-9);
}

// Set A, the defaults: Pt = -30 dBm, Gt = Gr = 0 dBi, f = 2.4 GHz, L = 0 dB, d0 = 1 m,
// alpha = 3.5, v = 6 dB, T = 290 K, B = 2 MHz, F = 10 dB, gamma = 10 dB, eta_eps = 0.05.
//   lambda = 299792458 / 2.4e9                       = 0.124914 m
//   Friis at d0: 20 log10(0.124914 / (4 pi 1))       = -40.0520 dB  -> Pr(d0) = -70.0520 dBm
//   PL(d0) = Pt - Pr(d0)                             = 40.0520 dB
//   kTB = 1.380649e-23 * 290 * 2e6 = 8.00776e-15 W   = -110.9649 dBm; N = -100.9649 dBm
//   SNR(1 m) = -30 - 40.0520 + 100.9649              = 30.9129 dB
//   d = 3 m: PL = 40.0520 + 35 log10(3) = 40.0520 + 16.6993 = 56.7513 dB; SNR = 14.2136 dB;
//            Pout = Q((14.2136 - 10) / 6) = Q(0.70227)  = 0.24125
//   eta_rd: margin at d0 = 30.9129 - 10 - 6 * 1.644854 = 11.0438 dB;
//           eta_rd = 1 * 10^(11.0438 / 35)               = 2.0679 m
TEST(RadioModel, HandWorkedSetA) {
  const RadioParameters p;  // the defaults are set A
  EXPECT_EQ(validate(p), "");
  EXPECT_NEAR(friisReceivedPowerDbm(p, 1.0), -70.0520, 1e-3);
  EXPECT_NEAR(meanPathLossDb(p, 1.0), 40.0520, 1e-3);
  EXPECT_NEAR(noisePowerDbm(p), -100.9649, 1e-3);
  EXPECT_NEAR(meanSnrDb(p, 1.0), 30.9129, 1e-3);
  EXPECT_NEAR(meanPathLossDb(p, 3.0), 56.7513, 1e-3);
  EXPECT_NEAR(meanSnrDb(p, 3.0), 14.2136, 1e-3);
  EXPECT_NEAR(outageProbability(p, 3.0), 0.24125, 1e-4);
  EXPECT_NEAR(robustRange(p), 2.0679, 1e-3);
  // By definition the outage at the robust range is the threshold.
  EXPECT_NEAR(outageProbability(p, robustRange(p)), p.outage_threshold, 1e-9);
}

// Set B: Pt = -25 dBm, Gt = Gr = 2 dBi, f = 915 MHz, L = 3 dB, d0 = 2 m, alpha = 2.8,
// v = 4 dB, T = 300 K, B = 1 MHz, F = 6 dB, gamma = 8 dB, eta_eps = 0.01.
//   lambda = 299792458 / 915e6                       = 0.327642 m
//   20 log10(0.327642 / (4 pi 2))                    = -37.6968 dB
//   Pr(d0) = -25 + 2 + 2 - 37.6968 - 3               = -61.6968 dBm; PL(d0) = 36.6968 dB
//   kTB = 1.380649e-23 * 300 * 1e6 = 4.14195e-15 W   = -113.8280 dBm; N = -107.8280 dBm
//   d = 20 m: PL = 36.6968 + 28 log10(10) = 64.6968 dB; SNR = -25 - 64.6968 + 107.8280
//            = 18.1312 dB; Pout = Q((18.1312 - 8) / 4) = Q(2.53279) = 0.005658
//   eta_rd: margin at d0 = (-25 - 36.6968 + 107.8280) - 8 - 4 * 2.326348 = 28.8258 dB;
//           eta_rd = 2 * 10^(28.8258 / 28)           = 21.405 m
TEST(RadioModel, HandWorkedSetB) {
  RadioParameters p;
  p.tx_power_dbm = -25.0;
  p.tx_gain_dbi = 2.0;
  p.rx_gain_dbi = 2.0;
  p.frequency_hz = 915e6;
  p.system_loss_db = 3.0;
  p.reference_distance_m = 2.0;
  p.path_loss_exponent = 2.8;
  p.shadowing_std_db = 4.0;
  p.temperature_k = 300.0;
  p.bandwidth_hz = 1e6;
  p.noise_figure_db = 6.0;
  p.snr_threshold_db = 8.0;
  p.outage_threshold = 0.01;
  EXPECT_EQ(validate(p), "");
  EXPECT_NEAR(friisReceivedPowerDbm(p, 2.0), -61.6968, 1e-3);
  EXPECT_NEAR(meanPathLossDb(p, 2.0), 36.6968, 1e-3);
  EXPECT_NEAR(noisePowerDbm(p), -107.8280, 1e-3);
  EXPECT_NEAR(meanPathLossDb(p, 20.0), 64.6968, 1e-3);
  EXPECT_NEAR(meanSnrDb(p, 20.0), 18.1312, 1e-3);
  EXPECT_NEAR(outageProbability(p, 20.0), 0.005658, 2e-6);
  EXPECT_NEAR(robustRange(p), 21.405, 2e-3);
  EXPECT_NEAR(outageProbability(p, robustRange(p)), 0.01, 1e-9);
}

// Outage grows with distance; more shadowing or a stricter threshold shrinks the range.
TEST(RadioModel, Monotonicity) {
  RadioParameters p;
  EXPECT_LT(outageProbability(p, 1.0), outageProbability(p, 2.0));
  const double base = robustRange(p);
  p.shadowing_std_db = 8.0;
  EXPECT_LT(robustRange(p), base);
  p.shadowing_std_db = 6.0;
  p.outage_threshold = 0.01;
  EXPECT_LT(robustRange(p), base);
  // Without shadowing the outage is a step at the deterministic range.
  p.shadowing_std_db = 0.0;
  const double range = robustRange(p);
  EXPECT_EQ(outageProbability(p, 0.99 * range), 0.0);
  EXPECT_EQ(outageProbability(p, 1.01 * range), 1.0);
}

TEST(RadioModel, ValidationNamesTheField) {
  RadioParameters p;
  p.outage_threshold = 1.5;
  EXPECT_NE(validate(p).find("outage_threshold"), std::string::npos);
  p = RadioParameters();
  p.path_loss_exponent = 0.0;
  EXPECT_NE(validate(p).find("path_loss_exponent"), std::string::npos);
  p = RadioParameters();
  p.frequency_hz = NAN;
  EXPECT_NE(validate(p).find("frequency_hz"), std::string::npos);
}
