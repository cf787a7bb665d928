#pragma once
// The likelihoods of knowledge-level fusion from a fault-insertion campaign: the confusion matrix
// of `emaphm campaign summary --json` (kind "emaphm.campaign_summary", docs/campaigns.md),
// rows = inserted failure modes (FMECA ids; the "healthy" row is dropped: the posterior is over
// failure modes, one of which is present), columns = diagnosis outputs with "none" (no
// detection) first, and each mode's linked output (`diagnosis_outputs` of the campaign).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emaphm/fusion/mode_posterior.h"

namespace emaphm::fusion {

struct CampaignConfusion {
  ConfusionTable table;
  std::vector<std::string> linked_output;  ///< per mode, "" when the campaign links none
};

/// Reads `path`. Throws InputError naming the file and key for another kind of file or a
/// missing or malformed entry.
[[nodiscard]] CampaignConfusion ReadCampaignConfusion(const std::string& path);

/// The diagnosis' own decision: output y isolates the one mode linked to it, -1 when no mode or
/// several modes are linked to y (and for "none").
[[nodiscard]] std::vector<int> LinkedOutputRule(const CampaignConfusion& c);

/// Knowledge-level fusion of a campaign's isolation.
struct CampaignFusion {
  std::vector<std::string> modes, outputs;
  std::vector<double> rates, prior;                 ///< per mode
  std::vector<std::vector<double>> posterior;       ///< [output][mode]
  std::vector<int> linked_rule, map_rule;           ///< per output
  /// Prior-weighted probability that a run of a mode is detected and isolated to it (output
  /// "none" never counts), with the linked outputs and with the MAP rule, on the campaign's own
  /// counts (the MAP rule is chosen on them, so its figure is in-sample).
  double linked_accuracy = 0.0, map_accuracy = 0.0;
  /// The same two figures on a second campaign's counts (`score`: other seeds), the rules
  /// chosen on the first: the held-out measurement of what the knowledge level adds. NaN
  /// without a second campaign.
  bool scored = false;
  double score_linked_accuracy = 0.0, score_map_accuracy = 0.0;
};

/// `rates`: the FMECA rate of every mode of `c` (same order). `score` (optional): a campaign of
/// the same failure modes on other seeds; the outputs are the union of both campaigns' columns
/// (an output one campaign never gave has zero counts there, so its MAP mode rests on the prior
/// and the smoothing), and the likelihood, the posterior and both rules come from `c` alone.
/// Throws InputError when `score` inserts a mode `c` does not.
[[nodiscard]] CampaignFusion FuseCampaign(const CampaignConfusion& c,
                                          const std::vector<double>& rates,
                                          const PosteriorOptions& options = {},
                                          const CampaignConfusion* score = nullptr);
[[nodiscard]] std::string FormatCampaignFusion(const CampaignFusion& f);
[[nodiscard]] nlohmann::json CampaignFusionToJson(const CampaignFusion& f);

}  // namespace emaphm::fusion
