#pragma once
// The digital twin of the Cranfield linear-actuator rig (docs/twin.md): its parameter table and
// the YAML that holds it (examples/twin/cranfield-rig.yaml, every assumption with its source).
//
// Test actuator: NEMA 34 hybrid stepper (ema/stepper.h) on a current-regulated microstepping
// drive, direct on a ball screw of lead l; the nut is pushed by the load actuator, whose
// load-cell loop holds a constant external force F_ext (+ = towards extension). A position
// loop (PI, period T_c) on the potentiometer turns the position error into the step rate.

#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/ema/stepper.h"

namespace emaphm::twin {

/// How the stepper's phase currents are computed.
enum class Electrical {
  kIdealCurrent,  ///< i = i* (the drive's current loop is fast against the motion)
  kFull,          ///< phase R-L circuits with back-EMF and the drive's regulator integrated
};
constexpr auto EnumNames(Electrical) {
  return std::array{EnumEntry{Electrical::kIdealCurrent, "ideal_current"},
                    EnumEntry{Electrical::kFull, "full"}};
}

/// A localised raceway defect (spall) at screw position x_d: while it lies inside the nut's
/// loaded ball track (|x - x_d| < nut_length / 2) each ball crossing it sinks into the pit and
/// is lifted out against its contact load, and the balls over the pit carry no preload, so the
/// screw sees the drag
///   T = (T_0 + c |F_ax|) (s(omega) + rho sin(N_pt theta / 2)) - T_r s(omega),
/// N_pt = pi D_p / d_b balls per turn passing at half the screw speed (faults.h gives T_0, c).
struct Spall {
  double position = 0.0;         ///< x_d [m] nut position with the defect under the nut centre
  double drag_torque = 0.0;      ///< T_0 [N*m] at zero axial force (preload alone)
  double drag_per_newton = 0.0;  ///< c [N*m/N] per newton of axial force
  double ripple = 1.0;           ///< rho [1] ball-pass ripple relative to the mean drag
  double preload_relief = 0.0;   ///< T_r [N*m] preload drag the unloaded balls no longer give
};

struct ScrewParams {
  double lead = 5.0e-3;           ///< l [m/rev]
  double inertia = 3.0e-5;        ///< J_s [kg*m^2] screw, coupling and reflected nut + load mass
  double stiffness = 2.0e7;       ///< k_ax [N/m] axial stiffness screw-nut-frame
  double backlash = 0.0;          ///< b [m] total axial play (0 for the preloaded nut)
  double nut_length = 0.04;       ///< [m] loaded ball track length
  double ball_diameter = 3.175e-3;  ///< d_b [m]
  double pitch_diameter = 0.016;    ///< D_p [m] ball circle diameter
  int balls = 60;                 ///< balls in the loaded circuits
  std::vector<Spall> spalls;
};

/// What lies between the screw's flank and the load (twin/nut.h): the nut with its carriage and
/// the load cell's moving half, and the load actuator that holds the load through the load cell.
/// With cell_stiffness = 0 the load force is ideal (F_L = F_ext).
struct LoadTrainParams {
  double nut_mass = 2.0;         ///< m_n [kg] nut, carriage, load cell's moving half
  double restitution = 0.5;      ///< e [1] of the take-up impact on the flank
  double cell_stiffness = 0.0;   ///< k_L [N/m] load cell and load-actuator train (0: ideal)
  double bandwidth = 125.0;      ///< omega_L [rad/s] load actuator's force loop
};

/// Friction [N at the nut] opposing the screw's surface speed v = r omega, acting on the screw
/// side of the play (motor and bearing losses, the ball contacts' rolling friction, which the
/// ball force transmits as torque, not as an axial force on the nut):
///   F_f = (F_c(dir) + F_1 P1(xi) + F_2 P2(xi) + mu |F_ext|) s(v / v_s) + c v,
/// and the seals' drag F_seal s(v_n / v_s), the one friction acting on the nut body itself.
/// F_c(dir) = F_c+ for extension (v > 0), F_c- for retraction (blended through s); P1, P2
/// Legendre polynomials of the stroke coordinate xi = 2 (x - low) / (high - low) - 1 (clamped to
/// [-1, 1]): friction varying along the stroke (screw straightness and alignment with the
/// guides, not in the README; tuned on healthy runs).
struct FrictionParams {
  double coulomb_extend = 20.0;   ///< F_c+ [N]
  double coulomb_retract = 20.0;  ///< F_c- [N]
  double load_coefficient = 0.05;  ///< mu [1]: Coulomb friction per newton of external load
  double seal_drag = 0.0;          ///< F_seal [N]
  double stroke_slope = 0.0;       ///< F_1 [N]
  double stroke_curvature = 0.0;   ///< F_2 [N]
  double viscous = 500.0;          ///< c [N*s/m]
  double smoothing_speed = 1.0e-3;  ///< v_s [m/s]
  double rotor_damping = 0.02;     ///< b_r [N*m*s/rad] rotor (bearing, eddy) damping
};

/// Position loop: step rate from u = K_p e + K_i integral(e) [m/s], e = set point - measured
/// position, evaluated every T_c and held; |u| <= v_max. The step generator ramps its rate
/// towards u at no more than a_max (a step-rate jump the rotor cannot follow would pull out).
struct ControllerParams {
  double kp = 5.0;            ///< K_p [1/s]
  double ki = 10.0;           ///< K_i [1/s^2]
  double period = 0.04;       ///< T_c [s]
  double max_speed = 0.1;     ///< v_max [m/s]
  double max_acceleration = 1.0;  ///< a_max [m/s^2] of the step generator
};

/// The trapezoidal motion: from `low` to `high` at constant speed, dwell, back; the recorded
/// cycle starts `lead_in` after the set point leaves `low` and omits the low-end dwell.
struct ProfileParams {
  double low = 0.020;         ///< [m]
  double high = 0.140;        ///< [m]
  double move_time = 5.0;     ///< [s] per stroke
  double dwell = 3.0;         ///< [s] at both ends
  double lead_in = 0.04;      ///< [s] recorded start after motion start
  double settle = 3.0;        ///< [s] simulated at rest before the cycle (low-end dwell)
};

/// Sensors as recorded: linear potentiometer (nut position) and Hall drive (supply) current,
/// both first-order filtered with tau and sampled every `sample_period`, with white noise.
struct SensorParams {
  double sample_period = 0.04;     ///< [s] (25 Hz)
  int samples = 324;               ///< per cycle
  double position_noise = 2.5e-4;  ///< [m] standard deviation
  double position_tau = 0.0;       ///< [s] (0: unfiltered)
  double current_noise = 0.03;     ///< [A]
  double current_tau = 0.02;       ///< [s]
  double current_offset = 0.0;     ///< [A] sensor offset
};

struct RigParams {
  ema::StepperParams motor;
  ema::StepperDriveParams drive;
  ScrewParams screw;
  LoadTrainParams load_train;
  FrictionParams friction;
  ControllerParams controller;
  ProfileParams profile;
  SensorParams sensors;
  Electrical electrical = Electrical::kIdealCurrent;
  double step = 1.0e-4;  ///< integration step [s] (kFull: <= 2 / (current_bandwidth + R/L))
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Reads a rig configuration (keys: motor, drive, screw, load_train, friction, controller, profile,
/// sensors, electrical, step; every key optional over the defaults above, unknown keys and
/// invalid values are InputErrors naming file:line:column and key).
[[nodiscard]] RigParams LoadRigParams(const std::string& path);
[[nodiscard]] RigParams ParseRigParams(const std::string& yaml_text, const std::string& name);
/// The table as YAML that LoadRigParams reads back to the same values (numbers written as
/// shortest round-trip text); `header` is written as comment lines at the top.
[[nodiscard]] std::string FormatRigParams(const RigParams& params, const std::string& header = "");

}  // namespace emaphm::twin
