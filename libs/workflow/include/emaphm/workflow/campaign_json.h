#pragma once
// JSON of an evaluation summary: the merged report (diagnosis::EvaluationToJson) with
// "runs_detail", one entry per run: {seed, dispersion: {key: value}, detections} for a simulated
// unit, {file, severity, detection_delay, false_alarms} for a recorded run.

#include <nlohmann/json.hpp>

#include "emaphm/workflow/campaign.h"

namespace emaphm::workflow {

[[nodiscard]] nlohmann::json EvaluationSummaryToJson(const EvaluationSummary& summary,
                                                     const diagnosis::EvaluationOptions& eval);

}  // namespace emaphm::workflow
