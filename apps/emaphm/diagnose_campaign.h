#pragma once
// Evaluation campaign: many seeded (and dispersed) simulations of one scenario, diagnosed in
// memory (used by `emaphm diagnose evaluate --scenario`).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/evaluation.h"

namespace emaphm::cli {

/// Parameter dispersion: value = nominal * (1 + relative_sigma * N(0, 1)), drawn per run from
/// RandomStream(seed, "dispersion." + key).
struct Dispersion {
  std::string key;
  double relative_sigma = 0.0;
};

/// Parses "key=relative_sigma" specs; throws InputError for malformed or unknown keys.
[[nodiscard]] std::vector<Dispersion> ParseDispersions(const std::vector<std::string>& specs);

struct CampaignOptions {
  std::string scenario;
  int runs = 1;
  uint64_t first_seed = 1;
  std::vector<std::string> overrides;  ///< --set key=value
  std::vector<Dispersion> dispersions;
};

[[nodiscard]] diagnosis::EvaluationTotals RunCampaign(const CampaignOptions& options,
                                                      const diagnosis::Calibration& calibration,
                                                      const diagnosis::DiagnosisOptions& dx,
                                                      const diagnosis::EvaluationOptions& eval,
                                                      nlohmann::json* per_run);

}  // namespace emaphm::cli
