#pragma once
// How an actuator is used, in the terms the degradation laws need: the winding temperature,
// the axial load and the ram speed, as a mix of duty segments (for example a landing-gear
// mission mix). A progression's rates follow from the time-weighted mean of its stress over the
// mix (progression.h: MeanStress), which is exact when the duty alternates fast compared with
// the growth of the damage.

#include <string>
#include <vector>

namespace emaphm::degradation {

/// One operating condition.
struct OperatingPoint {
  double winding_temperature = 293.15;  ///< [K]
  double ram_force = 0.0;               ///< [N] axial load through the screw (sign ignored)
  double ram_speed = 0.0;               ///< [m/s] ram speed (sign ignored)
};

/// A condition held for a fraction of the operating time.
struct DutySegment {
  std::string name;       ///< for messages ("retract", "taxi", ...)
  double fraction = 1.0;  ///< [1] share of the operating time
  OperatingPoint point;
};

/// The expected use: segments whose fractions sum to 1, flown as missions of a fixed length,
/// each mission one segment drawn with the fractions as probabilities.
struct Usage {
  std::vector<DutySegment> segments;
  /// [s] length of one mission; 0 = the segments alternate fast (the future use is the mean).
  double mission_duration = 0.0;

  /// Fractions in [0, 1] summing to 1 (within 1e-9), temperatures > 0, values finite,
  /// mission_duration >= 0.
  [[nodiscard]] bool IsValid(std::string* error) const;
};

}  // namespace emaphm::degradation
