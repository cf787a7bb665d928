#pragma once
// Reduced-order model of a stepper-driven ball-screw rig, identified per cycle by linear
// least squares (docs/validation-cranfield.md, "Rig model").
//
// Drive current (phases: dwell D, extension E, retraction R as 0/1 indicators, a = commanded
// acceleration [m/s^2] from the set point):
//   i_k = h D_k + (c_E + p_E1 P1(xi_k) + p_E2 P2(xi_k)) E_k
//             + (c_R + p_R1 P1(xi_k) + p_R2 P2(xi_k)) R_k + m a_k + eps_k
// with xi in [-1, 1] the commanded stroke coordinate and P1, P2 Legendre polynomials: the
// position-dependent part of screw friction (a raceway defect or dry patch at one place).
// Mechanically the motor torque is J*theta'' + T_f sgn(omega) + (lead / (2 pi eta)) F, so the
// moving currents split into a friction part and a load part:
//   i_f = (c_E + c_R)/2 - h   (friction + efficiency loss, A)    i_L = (c_R - c_E)/2   (A)
// and m is the inertia term (A s^2/m); likewise the stroke terms split into friction
// (p_E + p_R)/2 and load (p_R - p_E)/2 parts.
// Position tracking: error e = set_point - position [m] follows a second-order ARX model of
// the commanded motion (u_k = second difference of the set point [m]):
//   e_k = a1 e_{k-1} + a2 e_{k-2} + b0 u_k + b1 u_{k-1} + g_E E_k + g_R R_k + eps_k
// The poles of z^2 - a1 z - a2 give the tracking loop's natural frequency and damping; g_E and
// g_R are the steady lags while moving (stepper load angle).

#include <string>
#include <vector>

#include "emaphm/validation/cycle.h"

namespace emaphm::validation {

struct RigModelFit {
  double hold_current = 0.0;           ///< h [A]
  double friction_current = 0.0;       ///< i_f [A]
  double load_current = 0.0;           ///< i_L [A]
  double inertia = 0.0;                ///< m [A s^2/m]
  double friction_slope = 0.0;         ///< (p_E1 + p_R1)/2 [A]
  double friction_curvature = 0.0;     ///< (p_E2 + p_R2)/2 [A]
  double load_slope = 0.0;             ///< (p_R1 - p_E1)/2 [A]
  double load_curvature = 0.0;         ///< (p_R2 - p_E2)/2 [A]
  double current_rms[3] = {0, 0, 0};   ///< residual RMS of the current model: E, D, R [A]
  double a1 = 0.0, a2 = 0.0;           ///< tracking ARX autoregressive coefficients [1]
  double b0 = 0.0, b1 = 0.0;           ///< tracking ARX input coefficients [1]
  double lag_extension = 0.0;          ///< g_E [m]
  double lag_retraction = 0.0;         ///< g_R [m]
  double tracking_rms[3] = {0, 0, 0};  ///< residual RMS of the tracking model: E, D, R [m]
  bool ok = false;                     ///< false if a least-squares system was rank deficient
};

/// Number and names of the model features (the fields above, in declaration order).
[[nodiscard]] std::vector<std::string> RigModelFeatureNames();
/// Fits both models to one segmented cycle.
[[nodiscard]] RigModelFit FitRigModel(const RigCycle& cycle, const CycleSegments& segments);
/// Flattens a fit in RigModelFeatureNames() order.
[[nodiscard]] std::vector<double> RigModelFeatures(const RigModelFit& fit);

}  // namespace emaphm::validation
