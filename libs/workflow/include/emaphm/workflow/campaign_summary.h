#pragma once
// Scoring summary of a fault-insertion campaign store, named as in the DXF/DXC diagnostic
// benchmarking framework (NASA Ames / PARC; Kurtoglu et al. 2009): false-negative rate (missed
// detection), false-positive rate, time to detect, time to isolate, classification errors
// (the confusion matrix). Per failure mode and per severity level:
//   detection probability  p = k / n, n the runs with status ok, k those detected; 95 % Wilson
//                          interval  (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n),
//                          z = 1.959964
//   isolation probability  runs isolated to the correct output / n (same interval)
//   time to detect         median and 90th percentile (linear interpolation) of the delays
//   severity error         RMSE and bias of (estimate - mapped truth) over runs with an estimate
// Healthy runs: false alarms k over H operating hours; rate k / H and its one-sided 95 % upper
// bound lambda_u / H, P(Poisson(lambda_u) <= k) = 0.05 (k = 0: -ln 0.05 = 2.996).
// Every figure can be broken down by envelope point.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "emaphm/core/statistics.h"  // WilsonInterval, PoissonUpperBound, Quantile
#include "emaphm/workflow/campaign_run.h"

namespace emaphm::workflow {

/// Detection figures of a group of fault runs (a mode, a level, an envelope point).
struct DetectionFigures {
  int64_t runs = 0;        ///< all stored runs of the group
  int64_t scored = 0;      ///< runs with status ok (the denominator)
  /// isolated: the conclusion contains the mode's output (alone or in an ambiguity group);
  /// isolated_unique: it is that output alone.
  int64_t detected = 0, isolated = 0, isolated_unique = 0;
  std::array<double, 2> detection_interval{0, 1}, isolation_interval{0, 1};
  double detection_probability = 0.0, isolation_probability = 0.0;
  double unique_isolation_probability = 0.0;
  double median_delay_s = 0.0, p90_delay_s = 0.0;  ///< NaN when nothing was detected
  double median_isolation_s = 0.0;
  double severity_rmse = 0.0, severity_bias = 0.0;  ///< NaN without estimates
  int64_t severity_estimates = 0;
};

struct HealthyFigures {
  int64_t runs = 0, scored = 0, runs_with_alarm = 0, false_alarms = 0;
  double hours = 0.0;
  double rate_per_h = 0.0, rate_upper_95_per_h = 0.0;
};

struct ModeSummary {
  std::string id;
  std::string output, algorithm;  ///< from the diagnosis-output link ("" = none)
  DetectionFigures all;
  std::vector<std::pair<double, DetectionFigures>> levels;  ///< (inserted severity, figures)
  std::map<std::string, DetectionFigures> by_envelope;
};

struct CampaignSummary {
  std::string name, spec_hash;
  int64_t planned = 0, stored = 0;
  std::map<std::string, int64_t> by_status;
  std::vector<ModeSummary> modes;  ///< in plan order
  HealthyFigures healthy;
  std::map<std::string, HealthyFigures> healthy_by_envelope;
  std::vector<std::string> confusion_rows;     ///< modes then "healthy"
  std::vector<std::string> confusion_columns;  ///< "none", then the outputs
  std::vector<std::vector<int64_t>> confusion;
  /// Per linked algorithm: its modes' runs pooled, and the healthy false-alarm rate.
  struct AlgorithmFigures {
    std::vector<std::string> failure_modes;
    DetectionFigures detection;
  };
  std::map<std::string, AlgorithmFigures> algorithms;
};

/// Scores the stored runs with the campaign's diagnosis-output link.
[[nodiscard]] CampaignSummary SummarizeCampaign(const std::vector<RunRecord>& runs,
                                                const std::vector<DiagnosisOutputLink>& outputs);
/// Reads a store and summarizes it (InputError if it is not a campaign store).
[[nodiscard]] CampaignSummary SummarizeStore(const std::string& store_path);

/// JSON: {"kind": "emaphm.campaign_summary", "failure_modes": {ID: {...}}, "healthy": {...},
/// "confusion": {...}, "envelope": {...}, "algorithms": {...}} (docs/campaigns.md).
[[nodiscard]] nlohmann::json CampaignSummaryToJson(const CampaignSummary& s);
/// Plain-text table, one line per mode and level, then the healthy figures.
[[nodiscard]] std::string CampaignSummaryTable(const CampaignSummary& s);

}  // namespace emaphm::workflow
