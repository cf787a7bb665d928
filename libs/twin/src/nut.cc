#include "emaphm/twin/nut.h"

#include <cmath>

#include "emaphm/core/units.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/ema/blocks.h"

namespace emaphm::twin {

double ContactDamping(double stiffness, double mass, double restitution) {
  const double l = std::log(restitution);
  const double zeta = -l / std::sqrt(units::kPi * units::kPi + l * l);
  return 2.0 * zeta * std::sqrt(stiffness * mass);
}

NutStep StepNut(const LoadTrainParams& train, double stiffness, double backlash,
                const NutInputs& in, const FlankFriction& friction, double h, NutState* s) {
  const double m = train.nut_mass;
  const double c = ContactDamping(stiffness, m, train.restitution);
  const double other = s->load_force - in.seal_drag * SmoothSign(s->v / in.smoothing_speed);
  const double f_nut = friction(s->v);
  ema::ScrewParams unit;  // the dead zone alone: delta_e = DrivetrainForce with k = 1, c = 0
  unit.stiffness = 1.0;
  unit.damping = 0.0;
  unit.backlash = backlash;
  const double overlap = ema::DrivetrainForce(unit, in.screw - f_nut / stiffness - s->x, 0.0);
  NutStep out;
  double v_new = 0.0;
  if (overlap == 0.0) {
    v_new = s->v + h * other / m;
    out.screw_load = friction(in.screw_velocity);
  } else {
    // At the step's end: F_b = k (delta_e + h (v_r - v')) - F_f' (v' - v) + c (v_r - v'),
    // m (v' - v) / h = F_b + other; solved for v' (F_f' the friction's slope at v_n).
    const double eps = 1e-2 * in.smoothing_speed;
    const double slope = (friction(s->v + eps) - friction(s->v - eps)) / (2.0 * eps);
    const double g = stiffness * h + c;
    v_new = (m / h * s->v + stiffness * overlap + g * in.screw_velocity + slope * s->v + other) /
            (m / h + g + slope);
    out.ball_force = stiffness * overlap + g * (in.screw_velocity - v_new) - slope * (v_new - s->v);
    out.screw_load = f_nut + slope * (v_new - s->v) + out.ball_force;
  }
  s->v = v_new;
  s->x += h * v_new;
  if (train.cell_stiffness > 0.0) {
    s->load_force += h * (train.bandwidth * (in.external_load - s->load_force) +
                          train.cell_stiffness * (s->follow - s->v));
    s->follow += h * train.bandwidth * (s->v - s->follow);
  } else {
    s->load_force = in.external_load;
  }
  return out;
}

NutState NutAtRest(double stiffness, double backlash, double screw, double external_load) {
  const double side = external_load > 0.0 ? 1.0 : (external_load < 0.0 ? -1.0 : 0.0);
  return {screw + external_load / stiffness + 0.5 * backlash * side, 0.0, external_load, 0.0};
}

}  // namespace emaphm::twin
