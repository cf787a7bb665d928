#include "emaphm/twin/nut.h"

#include <cmath>

#include "emaphm/core/units.h"
#include "emaphm/ema/blocks.h"

namespace emaphm::twin {

double ContactDamping(double stiffness, double mass, double restitution) {
  const double l = std::log(restitution);
  const double zeta = -l / std::sqrt(units::kPi * units::kPi + l * l);
  return 2.0 * zeta * std::sqrt(stiffness * mass);
}

NutContact MakeNutContact(const LoadTrainParams& train, double stiffness, double backlash) {
  return {stiffness, backlash, ContactDamping(stiffness, train.nut_mass, train.restitution)};
}

double DeadZoneOverlap(double delta, double backlash) {
  ema::ScrewParams unit;  // DrivetrainForce with k = 1, c = 0 is delta_e itself
  unit.stiffness = 1.0;
  unit.damping = 0.0;
  unit.backlash = backlash;
  return ema::DrivetrainForce(unit, delta, 0.0);
}

void StepLoadTrain(const LoadTrainParams& train, double external_load, double h, NutState* s) {
  if (train.cell_stiffness > 0.0) {
    s->load_force += h * (train.bandwidth * (external_load - s->load_force) +
                          train.cell_stiffness * (s->follow - s->v));
    s->follow += h * train.bandwidth * (s->v - s->follow);
  } else {
    s->load_force = external_load;
  }
}

NutState NutAtRest(double stiffness, double backlash, double screw, double external_load) {
  const double side = external_load > 0.0 ? 1.0 : (external_load < 0.0 ? -1.0 : 0.0);
  return {screw + external_load / stiffness + 0.5 * backlash * side, 0.0, external_load, 0.0};
}

}  // namespace emaphm::twin
