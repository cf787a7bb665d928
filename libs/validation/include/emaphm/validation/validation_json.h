#pragma once
// JSON of the rig validation report (schema "emaphm.validation.rig/1",
// docs/validation-cranfield.md). Non-finite rates are null.

#include <nlohmann/json.hpp>

#include "emaphm/validation/rig_validation.h"

namespace emaphm::validation {

[[nodiscard]] nlohmann::json ValidationReportToJson(const ValidationReport& report);

}  // namespace emaphm::validation
