#pragma once
// The JSON document of a design report (schema emaphm.design.analysis/1, docs/design-model.md),
// keys in the documented order. Kept apart from report.h so that the main headers do not
// expose nlohmann.

#include <nlohmann/json.hpp>

#include "emaphm/design/report.h"

namespace emaphm::design {

[[nodiscard]] nlohmann::ordered_json ToJson(const CompiledModel& m, const DesignReport& r);

}  // namespace emaphm::design
