#pragma once
// Reduced-order (quasi-static) EMA model used by the model-based diagnosis.
//
// Derived from the full dynamic model (docs/model.md) by averaging over a short bin (default
// 10 ms, longer than the current-loop and commutation time scales, shorter than the motion):
//
//   torque balance at the motor shaft [N m]
//     kappa * k_t * i_eq = tau_c * sgn(w / w_s) + b * w + J * dw/dt + tau_L(F, w)
//     tau_L = s * F * (1/eta_d if s*F*w > 0 (motor drives the load) else eta_b)
//   (the simulator's transmission law: eta_d = eta_gear * eta_screw,forward applies only in the
//   driving power quadrant, eta_b = eta_gear * eta_screw,backward in the back-driven one; the
//   simulator blends the two over |P| < P_s = 1 W, which a 10 ms bin does not resolve)
//     sgn(u) = u / sqrt(1 + u^2)   (SmoothSign, core/waveforms.h: the simulator's Coulomb law)
//   electrical power balance at the DC bus [W]  (V = R(T) i + k_e w multiplied by i, summed over
//   the phases; L di/dt averages out over a bin)
//     V_bus * I_bus = kappa * (R(T) * sum_k i_k^2 + k_t * i_eq * w) + P_0
//     R(T) = R_ref * (1 + alpha * (T_w - T_ref))
//   kinematics and position sensor [m]
//     x = s * theta + x_0,  s = +-lead / (2 pi N)   x_meas = g * x + bias
//
// i_eq is the DC-equivalent (torque-producing) current computed from the measured phase currents
// and the encoder angle: i_eq = sum_k f_k(p theta + phi_0) i_k / c, with f_k the normalised
// back-EMF shape of phase k (trapezoidal with 120-degree flat top, or sinusoidal), c = 2
// (trapezoidal, six-step) or 1.5 (sinusoidal), so that the air-gap torque sum_k ke f_k i_k
// equals k_t i_eq with k_t = c ke. Without a usable angle the magnitude sqrt(sum i_k^2 / 2)
// with the sign of the drive's current demand is used instead. kappa = k_t,eff / k_t is the
// torque-constant ratio; a turn short in one phase with turns fraction n gives kappa = (2 + n) / 3
// (both for trapezoidal and sinusoidal back-EMF), so the single-phase severity is
// 1 - n = 3 (1 - kappa).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/time_series.h"
#include "emaphm/core/waveforms.h"

namespace emaphm::diagnosis {

/// Channel names the diagnosis reads (the simulator's signal-name contract by default).
struct SignalNames {
  std::string ram_position = "test.sensor.ram_position";  ///< [m] LVDT
  std::string motor_angle = "test.sensor.motor_angle";    ///< [rad] encoder
  std::array<std::string, 3> phase_current = {"test.sensor.phase_a_current",
                                              "test.sensor.phase_b_current",
                                              "test.sensor.phase_c_current"};  ///< [A]
  std::string bus_voltage = "test.sensor.bus_voltage";                         ///< [V]
  std::string bus_current = "test.sensor.bus_current";                         ///< [A]
  std::string winding_temperature = "test.sensor.winding_temperature";         ///< [K]
  std::string load_force = "bed.sensor.load_cell";             ///< [N], + opposes extension
  std::string current_command = "test.drive.current_command";  ///< [A] sign of i_eq
  std::string current_limited = "test.drive.current_limited";  ///< [1], optional

  /// (name, expected SI unit) of every required channel.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> Required() const;
};

/// Nominal (healthy) parameters of the reduced model. Calibration fills them from healthy data;
/// geometry and ratings come from the configuration.
struct ReducedModelParams {
  // Geometry and ratings (configuration).
  double lead = 0.005;                    ///< [m/rev] leadscrew lead
  double gear_ratio = 3.0;                ///< [1] motor turns per screw turn
  double current_limit = 7.0;             ///< [A] DC-equivalent drive current limit
  double temp_coefficient = 0.00393;      ///< [1/K] copper resistance coefficient
  double temp_ref = 293.15;               ///< [K] reference temperature of resistance_ref
  double friction_smoothing_speed = 0.5;  ///< [rad/s] w_s of sgn(w / w_s)
  // Calibrated.
  double torque_constant = 0.5;     ///< [N m/A] k_t for the DC-equivalent current
  double resistance_ref = 1.2;      ///< [ohm] per phase at temp_ref
  double bus_power_offset = 0.0;    ///< [W] P_0, drive and sensor standby losses
  double coulomb = 0.02;            ///< [N m] tau_c at the motor shaft
  double viscous = 3e-5;            ///< [N m s/rad] b
  double inertia = 2.5e-4;          ///< [kg m^2] J, rotor + reflected gearbox, screw, ram
  double efficiency_drive = 0.855;  ///< [1] eta_d, motor drives the load
  double efficiency_back = 0.76;    ///< [1] eta_b, load back-drives the motor
  /// [1] the efficiency tracker's eta_d on the calibration data (efficiency_tracker.h); tracked
  /// values enter the window as eta_d * tracked / this, so that the tracker measures the change
  /// from the calibrated unit (0 = none: tracked values are used as they are).
  double efficiency_drive_tracked_ref = 0.0;
  double position_scale = 0.0;   ///< [m/rad] s; 0 = derive from lead and gear_ratio
  double position_offset = 0.0;  ///< [m] x_0
  /// [m/N] c, axial compliance of screw, nut and bearings between the encoder and the ram:
  /// x = s theta + x_0 - c F (F the load-cell force, + = compression). 0 = rigid.
  double compliance = 0.0;

  /// s = position_scale, or lead / (2 pi gear_ratio) when position_scale is 0.
  [[nodiscard]] double Scale() const;
  /// Encoder-derived ram position s theta + x_0 - c F [m].
  [[nodiscard]] double EncoderPosition(double theta, double force) const {
    return Scale() * theta + position_offset - compliance * force;
  }
  /// Torque capacity k_t * current_limit [N m] (the reference of the friction fraction).
  [[nodiscard]] double TorqueCapacity() const { return torque_constant * current_limit; }
  [[nodiscard]] double Resistance(double temperature) const {
    return resistance_ref * (1.0 + temp_coefficient * (temperature - temp_ref));
  }
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// The model's signals sample by sample, in SI units, extracted from a TimeSeries.
struct SampleData {
  std::vector<double> t, theta, x_meas, i_eq, sum_i2, power, temperature, force;
  std::vector<unsigned char> limited;  ///< 1 where the drive limits current (or voltage)
  /// [A] measured phase currents i_a, i_b, i_c (phase_asymmetry.h; empty: not measured)
  std::array<std::vector<double>, 3> phase_current;
  [[nodiscard]] std::size_t size() const { return t.size(); }
};

/// How ExtractSamples forms i_eq: from the encoder angle and the back-EMF shape (core's
/// BackEmfShapeValue, waveforms.h), or as sqrt(sum i_k^2 / 2) with the sign of the current demand.
enum class CurrentMethod { kAngle, kCommandSign };
constexpr auto EnumNames(CurrentMethod) {
  return std::array{EnumEntry{CurrentMethod::kAngle, "angle"},
                    EnumEntry{CurrentMethod::kCommandSign, "command_sign"}};
}

/// Where the kinematic offset x_0 of x = s theta + x_0 comes from. The motor angle sensor counts
/// from zero at power-up (an incremental encoder; the simulator's motor angle starts at 0
/// whatever the ram position), so x_0 is the ram position when the run began: a property of the
/// run, not of the actuator. kRunStart references it on each run, as a drive homes an incremental
/// encoder on its absolute position sensor at power-up; kCalibration uses the calibration runs'
/// value (valid only when every run starts where they did).
enum class PositionReference { kRunStart, kCalibration };
constexpr auto EnumNames(PositionReference) {
  return std::array{EnumEntry{PositionReference::kRunStart, "run_start"},
                    EnumEntry{PositionReference::kCalibration, "calibration"}};
}

struct ExtractOptions {
  CurrentMethod current_method = CurrentMethod::kAngle;
  BackEmfShape back_emf = BackEmfShape::kTrapezoidal;
  int pole_pairs = 4;         ///< p
  double angle_offset = 0.0;  ///< [rad] electrical angle phi_0 of phase a's back-EMF zero
  /// Samples with a NaN in any used channel are dropped (and counted) instead of rejected.
  bool skip_nan = false;
  PositionReference position_reference = PositionReference::kRunStart;
  /// [s] span at the start of a run over which x_0 = mean(x_meas - s theta) is referenced. A
  /// position-sensor bias already present in this span is absorbed into x_0 (not observable
  /// without an absolute angle reference); a bias that appears later is measured against it.
  double position_reference_time = 1.0;
  /// File name used in error messages.
  std::string source_name = "<data>";
};

/// Extracts and checks the channels. Throws InputError naming the channel (and row) for a
/// missing channel, a wrong unit dimension, mismatched lengths, non-monotonic time or a NaN
/// (unless options.skip_nan; then *nan_skipped counts dropped rows).
[[nodiscard]] SampleData ExtractSamples(const TimeSeries& ts, const SignalNames& names,
                                        const ExtractOptions& options,
                                        std::size_t* nan_skipped = nullptr);

/// x_0 of one run: the mean of x_meas - s theta over the samples within `duration` of the first
/// one [m] (the run-start position reference; s = model.Scale()).
[[nodiscard]] double RunStartPositionOffset(const SampleData& data, const ReducedModelParams& model,
                                            double duration);
/// The model with position_offset referenced on this run when options.position_reference is
/// kRunStart (unchanged otherwise).
[[nodiscard]] ReducedModelParams ReferencedModel(const SampleData& data,
                                                 const ReducedModelParams& model,
                                                 const ExtractOptions& options);

/// Bin-averaged quantities entering the reduced model's equations.
struct Bin {
  double t = 0.0;                ///< [s] bin centre
  double w = 0.0;                ///< [rad/s] mean speed (angle difference over the bin)
  double dw = 0.0;               ///< [rad/s^2] acceleration from neighbouring bins
  double i_eq = 0.0;             ///< [A]
  double sum_i2 = 0.0;           ///< [A^2]
  double power = 0.0;            ///< [W]
  double temperature = 0.0;      ///< [K]
  double force = 0.0;            ///< [N]
  double theta = 0.0;            ///< [rad] mean angle
  double x_meas = 0.0;           ///< [m] mean measured position
  bool electrical_valid = true;  ///< false if a current-limited sample lies within the bin
  /// true if the sampled commutation ripple aliases near DC, biasing the bin mean (then also
  /// electrical_valid = false; MarkRippleAliasedBins)
  bool ripple_aliased = false;
  /// true if the ripple's alias lies below the bins' Nyquist rate: the bin mean passes it as a
  /// zero-mean error, so the bin is fitted but left out of the residual RMS
  bool ripple_passband = false;
  /// true if a current-limited sample lies within `window.residual_limit_guard` of the bin (but
  /// beyond `limit_guard`): the drive's recovery from the limit is still in the current, so the
  /// bin is fitted but left out of the residual RMS (MakeBins)
  bool near_limit = false;
};

/// Averages samples [begin, end) into bins of `bin_samples` samples. A bin whose span (with
/// `guard_samples` either side) contains a current-limited sample is marked invalid for the
/// torque and power equations; a valid one whose span with `residual_guard_samples` either side
/// contains one is marked near_limit (no bin when residual_guard_samples <= guard_samples).
[[nodiscard]] std::vector<Bin> MakeBins(const SampleData& data, std::size_t begin, std::size_t end,
                                        std::size_t bin_samples, std::size_t guard_samples,
                                        std::size_t residual_guard_samples = 0);

/// Marks the bins whose sampled currents cannot represent their mean because the logging rate
/// aliases the commutation ripple (issue 13, fourth round). Six-step (and sinusoidal PWM)
/// commutation leaves a torque and bus-current ripple at the harmonics h = 6k of the electrical
/// frequency f_e = p |w| / (2 pi). Sampled at f_s, harmonic h appears at its alias distance
///   d_h = |h f_e - m f_s|,   m = round(h f_e / f_s) >= 1
/// (measured at 262 rad/s, p = 4, f_s = 1 kHz: ripple amplitude 0.093 / 0.034 / 0.017 / 0.011 N m
/// at h = 6 / 12 / 18 / 24; 1 kHz bin means off the 10 kHz ones by up to 0.14 N m).
/// * bias: a window's constant-speed stretch (about half a window T_w) averages the alias to
///   |sinc(pi d T_w / 2)| <= 2 / (pi d T_w); below 10 %, d_h < 20 / (pi T_w), the bin mean is
///   biased alike over the stretch: ripple_aliased, not electrical_valid (for k = 1..harmonics);
/// * passband: d_6 < 1 / (2 T_b), below the Nyquist rate of the bin sequence, a bin of length T_b
///   passes the alias with >= 2/pi of its amplitude as a zero-mean bin-to-bin error: the bin is
///   fitted, but ripple_passband keeps it out of the residual RMS (the `unknown` indicator).
/// `harmonics` 0 marks nothing. Returns the number of bins marked ripple_aliased.
std::size_t MarkRippleAliasedBins(std::vector<Bin>* bins, double sample_rate, int pole_pairs,
                                  double bin_seconds, double window_seconds, int harmonics);
/// The alias distance d_h [Hz] of harmonic h of f_e = p |w| / (2 pi) sampled at f_s, for
/// m >= 1 (h f_e below f_s / 2 is no alias: +inf).
[[nodiscard]] double RippleAliasDistance(double w, int pole_pairs, int harmonic,
                                         double sample_rate);

/// Load torque reflected to the motor shaft [N m], with the efficiency of the power direction:
/// s F / eta_d if s F w > 0 (driving quadrant), s F eta_b otherwise; eta_d = p.efficiency_drive.
[[nodiscard]] double ReflectedLoadTorque(const ReducedModelParams& p, double force, double w);
/// The same with a given driving efficiency eta_d (the window estimator's nuisance parameter).
[[nodiscard]] double ReflectedLoadTorque(const ReducedModelParams& p, double force, double w,
                                         double efficiency_drive);
/// True if the load absorbs motor power in this bin (s F w > 0): only then does eta_d enter.
[[nodiscard]] inline bool DrivingQuadrant(const ReducedModelParams& p, double force, double w) {
  return p.Scale() * force * w > 0.0;
}

/// Residuals of the three equations for one bin (measured minus modelled), for the given
/// fault-sensitive parameters.
struct ModelState {
  double kappa = 1.0;           ///< [1] torque-constant ratio
  double coulomb = 0.0;         ///< [N m]
  double viscous = 0.0;         ///< [N m s/rad]
  double resistance_ref = 0.0;  ///< [ohm]
  double gain = 1.0;            ///< [1] position-sensor gain
  double bias = 0.0;            ///< [m] position-sensor bias
  double inertia = 0.0;         ///< [kg m^2] J (units differ by a few %; estimated with a prior)
  /// [1] eta_d, driving-quadrant transmission efficiency (units differ; a nuisance parameter
  /// estimated with a prior so that a low-efficiency unit is not taken for a winding short)
  double efficiency_drive = 1.0;
};
[[nodiscard]] double TorqueResidual(const ReducedModelParams& p, const ModelState& s, const Bin& b);
[[nodiscard]] double PowerResidual(const ReducedModelParams& p, const ModelState& s, const Bin& b);
[[nodiscard]] double PositionResidual(const ReducedModelParams& p, const ModelState& s,
                                      const Bin& b);
/// The nominal state (kappa 1, calibrated friction, resistance, inertia and eta_d, gain 1,
/// bias 0).
[[nodiscard]] ModelState NominalState(const ReducedModelParams& p);

}  // namespace emaphm::diagnosis
