#pragma once
// The synthetic unit the calibration and pipeline tests share (synthetic_plant.h): an 8 s
// sine-and-rectangular-load run of a unit with the reduced model's friction, inertia and bus
// power offset, a fine encoder, per seed.
#include <cstdint>

#include "emaphm/diagnosis/synthetic_plant.h"

namespace emaphm::diagnosis::test_support {

inline SyntheticPlantOptions CalibrationPlant(uint64_t seed) {
  SyntheticPlantOptions o;
  o.duration = 8.0;
  o.seed = seed;
  o.model.coulomb = 0.05;
  o.model.viscous = 2e-4;
  o.model.inertia = 2e-4;
  o.model.bus_power_offset = 4.0;
  o.encoder_counts = 16384;
  return o;
}

}  // namespace emaphm::diagnosis::test_support
