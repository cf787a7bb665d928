#pragma once
// Health-condition labels of the Cranfield linear-actuator data set
// (../shared/data/cranfield-linear-actuator/README.md): "normal", or a seeded fault type and
// stage, "lackLubrication<N>", "backlash<N>", "spalling<N>" (N = 1..99, higher = more severe).

#include <array>
#include <string>

#include "emaphm/core/enum_names.h"

namespace emaphm::validation {

/// Seeded fault type of a rig condition (the isolation classes are the three faults).
enum class RigFault { kNone = -1, kLubrication = 0, kBacklash = 1, kSpalling = 2 };
constexpr auto EnumNames(RigFault) {
  return std::array{
      EnumEntry{RigFault::kNone, "none"}, EnumEntry{RigFault::kLubrication, "lubrication"},
      EnumEntry{RigFault::kBacklash, "backlash"}, EnumEntry{RigFault::kSpalling, "spalling"}};
}
inline constexpr int kRigFaultClasses = 3;

/// Fault type and stage of a condition label: "normal" -> (kNone, 0), "lackLubrication2" ->
/// (kLubrication, 2), "backlash1", "spalling8". False for an unknown label.
[[nodiscard]] bool ParseRigCondition(const std::string& label, RigFault* fault, int* stage);

/// Label order for reports: by fault type, then stage; labels that do not parse by name.
[[nodiscard]] bool RigConditionLess(const std::string& a, const std::string& b);

/// The accepted label forms, for messages ("normal, lackLubrication<N>, backlash<N> or ...").
[[nodiscard]] std::string RigConditionChoices();

}  // namespace emaphm::validation
