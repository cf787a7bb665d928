#pragma once
// Text output of the rig validation: the side-by-side table of the monitors and the per-cycle
// feature table (JSON: validation_json.h).

#include <string>
#include <vector>

#include "emaphm/validation/rig_validation.h"

namespace emaphm::validation {

/// Side-by-side text table of the monitors: false alarms, detection per condition, isolation
/// and stage-transfer accuracy [%], then the isolation confusion matrices.
[[nodiscard]] std::string FormatValidationReport(const ValidationReport& report);

/// CSV with a header "set,source,condition,run,cycle,load_N,<CycleFeatureNames>" and one row per
/// record (set = "train" or "test"); numbers as shortest round-trip text.
[[nodiscard]] std::string FormatFeatureTable(const std::vector<CycleRecord>& train,
                                             const std::vector<CycleRecord>& test,
                                             const FeatureOptions& options);

}  // namespace emaphm::validation
