#pragma once
// One trapezoidal motion cycle of the rig twin (rig_params.h), sampled as the Cranfield files
// record it: set point, potentiometer position and Hall drive current at 25 Hz.
//
// Mechanics (rotor and screw as one inertia J = J_r + J_s; the nut a mass behind the play,
// twin/nut.h):
//   J omega' = T_e(theta, i) - b_r omega - r F_ax - T_spall(x_n, omega),   r = l / (2 pi)
//   F_ax = F_f + F_b, the screw-side friction F_f and the ball force F_b on the nut (+: towards
//   extension), through the compliance k_ax; at rest and in slow motion F_b = F_seal s - F_ext
//   and x_n = r theta - F_ax / k_ax -/+ b / 2: the load keeps the play closed unless the
//   nut-side forces (seals, the nut's inertia, the load train's lag) exceed it.
// Drive: microstep currents of amplitude I on the commanded angle theta_c = x_c / r, with
// x_c' = u from the position loop; I = I_run lowered (first order, 5 ms) to the amplitude that
// keeps the supply current at its limit: R I^2 = eta_d (i_lim V_bus - P_q) - T_e omega.
// Supply current i_s by power balance (ema::StepperSupplyCurrent). Semi-implicit Euler with
// the fixed step RigParams::step.

#include <cstdint>
#include <vector>

#include "emaphm/twin/rig_params.h"
#include "emaphm/validation/cycle.h"

namespace emaphm::twin {

struct CycleRequest {
  double load = 0.0;      ///< F_ext [N] (+ pushes towards extension; recorded "+20 kgf")
  bool noise = true;      ///< sensor noise on (off: the expected traces)
  uint64_t seed = 1;
  int run = 0;
  int cycle = 0;
  std::string condition = "normal";
};

struct SimulatedCycle {
  validation::RigCycle cycle;        ///< as a recorded cycle (SI units)
  std::vector<double> position_error;  ///< set point - measured position [m]
  bool pulled_out = false;           ///< lost synchronism (|N_r (theta - theta_c)| > pi)
  double max_load_angle = 0.0;       ///< max |N_r (theta - theta_c)| [rad electrical]
  double max_supply_current = 0.0;   ///< [A] before the sensor
};

/// Commanded position [m] at recording time t [s] (t = 0 at the first recorded sample).
[[nodiscard]] double SetPoint(const ProfileParams& profile, double t);

/// Simulates one cycle. `params` must be valid (RigParams::IsValid).
[[nodiscard]] SimulatedCycle SimulateRigCycle(const RigParams& params, const CycleRequest& request);

}  // namespace emaphm::twin
