#pragma once
// Knowledge-level fusion on the rig (fusion/mode_posterior.h): the isolation of each monitor as a
// posterior over the three seeded fault types, with the FMECA's mode rates as priors and the
// monitor's held-out outcomes as likelihoods,
//   L(y | m) = P(output y | fault m),  y in {none (not detected), lubrication, backlash, spalling},
// so that L carries the detection probability as well as the confusion of detected cycles:
//   P(m | y) ~ P(m) pd_m P(y | m, detected)   for a detected output y.
// The likelihood comes from cycles the monitor did not train on: in a train-test evaluation from
// leave-one-run-out over the training runs, scored on the test runs; in leave-one-run-out, from
// the same held-out outcomes (then the MAP rule is chosen on the cycles it is scored on).

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emaphm/fusion/mode_posterior.h"
#include "emaphm/validation/rig_validation.h"

namespace emaphm::validation {

/// The FMECA failure mode (examples/models/ema-generic.yaml) that a rig fault type stands for:
/// lubrication -> ballscrew.lubrication_loss, backlash -> ballscrew.track_wear (ball and track
/// wear: preload loss, backlash), spalling -> ballscrew.spalling.
[[nodiscard]] const char* RigFaultFmecaMode(RigFault fault);

/// Rows lubrication, backlash, spalling; columns none, lubrication, backlash, spalling.
[[nodiscard]] fusion::ConfusionTable RigOutcomeTable(const MonitorResult& monitor);

struct RigKnowledgeMonitor {
  std::string name;
  std::vector<std::vector<double>> posterior;  ///< [output][mode] P(mode | output)
  std::vector<int> map_rule;                   ///< MAP mode per output (none included)
  /// [1] prior-weighted probability that a fault cycle is detected and isolated correctly
  /// (fusion::PriorWeightedAccuracy over all its fault cycles, "none" never correct), with the
  /// classifier's own decision and with the MAP decision.
  double classifier_accuracy = 0.0, map_accuracy = 0.0;
};

struct RigKnowledgeReport {
  std::array<double, kRigFaultClasses> rates{};  ///< FMECA mode rates [per 10^6 h]
  std::vector<double> prior;
  std::string likelihood;  ///< where the likelihoods came from
  std::vector<RigKnowledgeMonitor> monitors;
};

/// Fuses every monitor of `scored` with the likelihoods of the same monitor in `likelihood`.
[[nodiscard]] RigKnowledgeReport FuseRigKnowledge(const ValidationReport& likelihood,
                                                  const ValidationReport& scored,
                                                  const std::array<double, kRigFaultClasses>& rates,
                                                  const std::string& likelihood_source,
                                                  const fusion::PosteriorOptions& options = {});

/// Fuses `scored` (RunRigValidation(train, test, options)) choosing the likelihoods as in the
/// header comment: leave-one-run-out over `train` when there was a test set and `train` has at
/// least 3 runs, otherwise the scored outcomes themselves (the MAP rule is then in-sample).
[[nodiscard]] RigKnowledgeReport FuseRigKnowledge(const std::vector<CycleRecord>& train,
                                                  bool had_test, const ValidationReport& scored,
                                                  const ValidationOptions& options,
                                                  const std::array<double, kRigFaultClasses>& rates);

/// The text table (priors, accuracies side by side, posteriors of rig_model and fused).
[[nodiscard]] std::string FormatRigKnowledge(const RigKnowledgeReport& report);
[[nodiscard]] nlohmann::json RigKnowledgeToJson(const RigKnowledgeReport& report);

}  // namespace emaphm::validation
