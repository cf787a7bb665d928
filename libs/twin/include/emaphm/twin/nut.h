#pragma once
// The nut of the rig twin between the screw and the load (docs/twin.md, section 1). The axial
// compliance k_ax joins the screw (r theta) to the flank, where the screw-side friction F_f acts
// (the ball contacts' rolling friction and everything the healthy tuning lumps with it); across
// the play b the flank meets the nut of mass m_n, which the load cell pushes with F_L:
//   flank force balance (massless): k_ax (r theta - x_s) = F_f(v_s) + F_b
//   m_n v_n' = F_b + F_L - F_seal s(v_n / v_s)
//   F_b = k_ax delta_e + c delta_e'  in contact, 0 across the play (ema::DrivetrainForce),
//   delta = r theta - F_f / k_ax - x_n,  delta_e = delta - clamp(delta, -b/2, b/2),
// with c = 2 zeta sqrt(k_ax m_n) and zeta from the take-up restitution e,
//   zeta = -ln e / sqrt(pi^2 + ln^2 e)   (a linear contact rebounds at e times its impact speed).
// In contact the flank moves with the nut and F_f is taken at v_n; across the play the flank
// follows the screw, F_f at r omega. In slow motion x_n = r theta - (F_f + F_b) / k_ax, F_b =
// F_seal s - F_L: the load keeps the play closed unless the nut-side forces exceed it.
// The load actuator holds F_L at F_ext through its force loop of bandwidth omega_L, following
// the nut's velocity (feed-forward v_f, lagging at omega_L):
//   F_L' = omega_L (F_ext - F_L) + k_L (v_f - v_n),   v_f' = omega_L (v_n - v_f),
// so slow motion sees F_L = F_ext, an acceleration a the error -k_L a / omega_L^2 (the load
// train's apparent mass), a jump of the nut the load cell's stiffness k_L; k_L = 0: F_L = F_ext.
// Contact and friction are integrated implicitly in v_n (friction linearised), the load train
// semi-implicitly.

#include "emaphm/core/waveforms.h"
#include "emaphm/twin/rig_params.h"

namespace emaphm::twin {

struct NutState {
  double x = 0.0;           ///< x_n [m]
  double v = 0.0;           ///< v_n [m/s]
  double load_force = 0.0;  ///< F_L [N] on the nut (+: towards extension)
  double follow = 0.0;      ///< v_f [m/s] the load actuator's velocity feed-forward
};

/// The screw's side at one step and the forces on the nut.
struct NutInputs {
  double screw = 0.0;             ///< r theta [m]
  double screw_velocity = 0.0;    ///< r omega [m/s]
  double external_load = 0.0;     ///< F_ext [N] commanded
  double seal_drag = 0.0;         ///< F_seal [N]
  double smoothing_speed = 1e-3;  ///< v_s [m/s]
};

/// delta_e = delta - clamp(delta, -b/2, b/2), the dead zone of ema::DrivetrainForce.
[[nodiscard]] double DeadZoneOverlap(double delta, double backlash);
/// The load train's step (F_L, v_f) after the nut's; F_L = F_ext when k_L = 0.
void StepLoadTrain(const LoadTrainParams& train, double external_load, double h, NutState* s);

struct NutStep {
  double ball_force = 0.0;  ///< F_b [N] on the nut
  double screw_load = 0.0;  ///< F_f + F_b [N], the axial load the screw carries (its torque / r)
};

/// The contact of flank and nut: stiffness k, total play b, damping c (ContactDamping).
struct NutContact {
  double stiffness = 0.0;  ///< k [N/m] (k_ax)
  double backlash = 0.0;   ///< b [m]
  double damping = 0.0;    ///< c [N*s/m]
};

/// Contact damping c [N*s/m] of a linear contact k on the mass m that rebounds at restitution e.
[[nodiscard]] double ContactDamping(double stiffness, double mass, double restitution);
[[nodiscard]] NutContact MakeNutContact(const LoadTrainParams& train, double stiffness,
                                        double backlash);

/// Advances the nut by h [s]; `friction(v)` is the screw-side friction F_f [N] at the flank's
/// velocity v [m/s].
template <class Friction>
NutStep StepNut(const LoadTrainParams& train, const NutContact& contact, const NutInputs& in,
                const Friction& friction, double h, NutState* s) {
  const double m = train.nut_mass, k = contact.stiffness;
  const double other = s->load_force - in.seal_drag * SmoothSign(s->v / in.smoothing_speed);
  const double f_nut = friction(s->v);
  NutStep out;
  double v_new = 0.0;
  const double overlap = DeadZoneOverlap(in.screw - f_nut / k - s->x, contact.backlash);
  if (overlap == 0.0) {
    v_new = s->v + h * other / m;
    out.screw_load = friction(in.screw_velocity);
  } else {
    // At the step's end: F_b = k (delta_e + h (v_r - v')) - F_f' (v' - v) + c (v_r - v'),
    // m (v' - v) / h = F_b + other; solved for v' (F_f' the friction's slope at v_n).
    const double eps = 1e-2 * in.smoothing_speed;
    const double slope = (friction(s->v + eps) - friction(s->v - eps)) / (2.0 * eps);
    const double g = k * h + contact.damping;
    v_new = (m / h * s->v + k * overlap + g * in.screw_velocity + slope * s->v + other) /
            (m / h + g + slope);
    out.ball_force = k * overlap + g * (in.screw_velocity - v_new) - slope * (v_new - s->v);
    out.screw_load = f_nut + slope * (v_new - s->v) + out.ball_force;
  }
  s->v = v_new;
  s->x += h * v_new;
  StepLoadTrain(train, in.external_load, h, s);
  return out;
}

/// The nut at rest on its flank under the load F_ext (F_b = -F_ext, no friction): x_n =
/// r theta + F_ext / k + sign(F_ext) b / 2, F_L = F_ext.
[[nodiscard]] NutState NutAtRest(double stiffness, double backlash, double screw,
                                 double external_load);

}  // namespace emaphm::twin
