#pragma once
// JSON of the diagnosis results: the run summary, the calibration file
// (format "emaphm-diagnosis-calibration", docs/diagnosis.md) and the evaluation report.
// Non-finite numbers are written as null.

#include <nlohmann/json.hpp>
#include <string>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/evaluation.h"

namespace emaphm::diagnosis {

/// Machine-readable summary of a run (counts, events, final state, thresholds).
[[nodiscard]] nlohmann::json SummaryToJson(const DiagnosisResult& result,
                                           const Calibration& calibration);

[[nodiscard]] nlohmann::json CalibrationToJson(const Calibration& c);
/// Throws InputError naming `source` and the key for a missing or malformed entry.
[[nodiscard]] Calibration CalibrationFromJson(const nlohmann::json& j, const std::string& source);

/// Report: RMSE (absolute and % of full scale), delays, rates, confusion matrix, accuracy.
[[nodiscard]] nlohmann::json EvaluationToJson(const EvaluationTotals& t,
                                              const EvaluationOptions& eval);

}  // namespace emaphm::diagnosis
