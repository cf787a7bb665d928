#pragma once
// The names, units and meanings of the laws' parameters, once, for every reader of them: the
// prognostics configuration today, the simulator's scenario files when the test bed drives its
// fault targets from the laws. Ranges are checked by the structs' IsValid.

#include <span>

#include "emaphm/degradation/insulation.h"
#include "emaphm/degradation/wear.h"

namespace emaphm::degradation {

template <typename Params>
struct ParameterEntry {
  const char* name;         ///< key in files ("reference_life")
  const char* unit;         ///< SI unit ("s", "K", "1", "Pa", "1/s", "1/sqrt(s)")
  const char* description;  ///< one line
  double Params::*member;
};

[[nodiscard]] std::span<const ParameterEntry<InsulationParams>> InsulationParameterTable();
/// Wear parameters; the severity unit is the mechanism's (friction fraction or m).
[[nodiscard]] std::span<const ParameterEntry<WearParams>> WearParameterTable();

}  // namespace emaphm::degradation
