#pragma once
// A quasi-static EMA "plant" that generates the simulator's sensor channels from the reduced
// model's own equations (reduced_model.h) with known, time-varying parameters, sensor noise,
// encoder quantisation and a real current limit. Used to test that the estimators recover
// known parameters and to benchmark them without running the full simulator.
//
// Motion: x(t) = x_mid + A sin(2 pi f t), or cosine moves with dwell (`dwell`); load: F(t) = F0 + F1 * square(2 pi f_L t); motor angle
// theta = (x - x_0 + c F + (b/2) sgn F) / s (model.compliance c, free play b; the load steps are
// not smoothed: w from x).
// The drive delivers i_eq = tau_required / (kappa k_t), clipped at the current limit (flagged);
// phase currents follow 120-degree block commutation on theta_e = pole_pairs * theta.

#include <cstdint>
#include <functional>

#include "emaphm/core/time_series.h"
#include "emaphm/diagnosis/reduced_model.h"

namespace emaphm::diagnosis {

struct SyntheticPlantOptions {
  ReducedModelParams model;                                             ///< true nominal parameters
  double duration = 10.0;                                               ///< [s]
  double sample_rate = 1000.0;                                          ///< [Hz]
  double x_mid = 0.05, amplitude = 0.03, frequency = 0.5;               ///< [m], [m], [Hz]
  /// [1] of each half cycle at rest at the end of the stroke (0: the sine above). With dwell d
  /// each half cycle 1 / (2 f) is a cosine move from one end to the other over (1 - d) of it,
  /// x = x_mid - dir A cos(pi tau / T_m), then rest (a trapezoid-like move with dwell).
  double dwell = 0.0;
  double load_mean = 3000.0, load_step = 1500.0, load_frequency = 0.2;  ///< [N], [N], [Hz]
  double temperature_start = 300.0, temperature_rate = 0.2;             ///< [K], [K/s]
  int pole_pairs = 4;
  double bus_voltage = 270.0;  ///< [V]
  // Noise (standard deviations) and resolution.
  double current_noise = 0.05;     ///< [A]
  double voltage_noise = 0.5;      ///< [V]
  double force_noise = 10.0;       ///< [N]
  double position_noise = 2e-5;    ///< [m]
  double temperature_noise = 0.1;  ///< [K]
  double encoder_counts = 4096;    ///< per revolution
  uint64_t seed = 1;
  // Fault schedules (functions of time): torque-constant ratio, extra Coulomb friction as a
  // fraction of the torque capacity, position-sensor bias [m] and gain.
  std::function<double(double)> kappa = [](double) { return 1.0; };
  std::function<double(double)> friction_fraction = [](double) { return 0.0; };
  std::function<double(double)> sensor_bias = [](double) { return 0.0; };
  std::function<double(double)> sensor_gain = [](double) { return 1.0; };
  /// Total drivetrain free play [m]: the ram lags the screw by b/2 on the loaded flank,
  /// theta = (x - x_0 + c F + (b/2) sgn F) / s (no truth channel).
  std::function<double(double)> backlash = [](double) { return 0.0; };
};

/// Generates the channels of the signal-name contract (plus fault truth channels
/// fault.test.motor.phase_a.turns_fraction.gain, fault.test.bearing.friction.offset,
/// fault.test.sensor.ram_position.bias) at `sample_rate`.
[[nodiscard]] TimeSeries GenerateSyntheticRun(const SyntheticPlantOptions& options);

}  // namespace emaphm::diagnosis
