#include "emaphm/validation/rig_fusion.h"

#include <fmt/format.h>

#include <set>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"

namespace emaphm::validation {
namespace {

constexpr std::array<const char*, kRigFaultClasses + 1> kOutputs = {"none", "lubrication",
                                                                    "backlash", "spalling"};

}  // namespace

const char* RigFaultFmecaMode(RigFault fault) {
  switch (fault) {
    case RigFault::kLubrication: return "ballscrew.lubrication_loss";
    case RigFault::kBacklash: return "ballscrew.track_wear";
    case RigFault::kSpalling: return "ballscrew.spalling";
    case RigFault::kNone: break;
  }
  return "";
}

fusion::ConfusionTable RigOutcomeTable(const MonitorResult& m) {
  fusion::ConfusionTable t;
  t.outputs.assign(kOutputs.begin(), kOutputs.end());
  std::array<int, kRigFaultClasses> cycles{}, detected{};
  for (const auto& [condition, n] : m.cycles) {
    RigFault f{};
    int stage = 0;
    if (!ParseRigCondition(condition, &f, &stage) || f == RigFault::kNone) continue;
    cycles[std::size_t(f)] += n;
    if (const auto it = m.detected.find(condition); it != m.detected.end()) {
      detected[std::size_t(f)] += it->second;
    }
  }
  for (int a = 0; a < kRigFaultClasses; ++a) {
    t.modes.emplace_back(EnumName(RigFault(a)));
    std::vector<double> row{double(cycles[std::size_t(a)] - detected[std::size_t(a)])};
    for (int b = 0; b < kRigFaultClasses; ++b) row.push_back(m.confusion[a][b]);
    t.counts.push_back(row);
  }
  return t;
}

RigKnowledgeReport FuseRigKnowledge(const ValidationReport& likelihood,
                                    const ValidationReport& scored,
                                    const std::array<double, kRigFaultClasses>& rates,
                                    const std::string& likelihood_source,
                                    const fusion::PosteriorOptions& options) {
  EMAPHM_CHECK(likelihood.monitors.size() == scored.monitors.size(), "same monitors");
  RigKnowledgeReport out;
  out.rates = rates;
  out.likelihood = likelihood_source;
  const std::vector<int> classifier_rule = {-1, 0, 1, 2};
  for (std::size_t k = 0; k < scored.monitors.size(); ++k) {
    const fusion::ModePosterior p(RigOutcomeTable(likelihood.monitors[k]),
                                  std::vector<double>(rates.begin(), rates.end()), options);
    out.prior = p.prior();
    RigKnowledgeMonitor r;
    r.name = scored.monitors[k].name;
    for (int y = 0; y < p.outputs(); ++y) r.posterior.push_back(p.Posterior(y));
    r.map_rule = p.MapRule();
    const fusion::ConfusionTable outcomes = RigOutcomeTable(scored.monitors[k]);
    std::vector<int> map_detected = r.map_rule;
    map_detected[0] = -1;  // an undetected cycle is not isolated
    r.classifier_accuracy = fusion::PriorWeightedAccuracy(outcomes, p.prior(), classifier_rule);
    r.map_accuracy = fusion::PriorWeightedAccuracy(outcomes, p.prior(), map_detected);
    out.monitors.push_back(r);
  }
  return out;
}

RigKnowledgeReport FuseRigKnowledge(const std::vector<CycleRecord>& train, bool had_test,
                                    const ValidationReport& scored,
                                    const ValidationOptions& options,
                                    const std::array<double, kRigFaultClasses>& rates) {
  std::set<int> runs;
  for (const CycleRecord& r : train) runs.insert(r.run);
  if (had_test && runs.size() >= 3) {
    return FuseRigKnowledge(RunRigValidation(train, {}, options), scored, rates,
                            "leave-one-run-out over the training runs");
  }
  return FuseRigKnowledge(scored, scored, rates,
                          had_test ? "the scored outcomes (in-sample MAP rule: fewer than 3 "
                                     "training runs for held-out likelihoods)"
                                   : "the same leave-one-run-out outcomes (in-sample MAP rule)");
}

std::string FormatRigKnowledge(const RigKnowledgeReport& report) {
  std::string out = fmt::format(
      "Knowledge-level fusion (priors: FMECA rates lubrication {:.3g}, backlash {:.3g}, spalling "
      "{:.3g} per 10^6 h -> {:.3f} / {:.3f} / {:.3f}; likelihoods: {})\n",
      report.rates[0], report.rates[1], report.rates[2], report.prior[0], report.prior[1],
      report.prior[2], report.likelihood);
  out += fmt::format("{:<22} {:>15} {:>15}   MAP mode for none / lub / backlash / spalling\n",
                     "P(detect+isolate) %", "classifier", "MAP posterior");
  for (const RigKnowledgeMonitor& m : report.monitors) {
    std::string rule;
    for (int v : m.map_rule) rule += fmt::format(" {}", EnumName(RigFault(v)));
    out += fmt::format("  {:<20} {:>15.1f} {:>15.1f}  {}\n", m.name, 100.0 * m.classifier_accuracy,
                       100.0 * m.map_accuracy, rule);
  }
  for (const RigKnowledgeMonitor& m : report.monitors) {
    if (m.name != "rig_model" && m.name != "fused") continue;
    out += fmt::format("P(fault | output), {} (rows output; columns lub, backlash, spalling):\n",
                       m.name);
    for (std::size_t y = 0; y < m.posterior.size(); ++y) {
      out += fmt::format("  {:<12} {:.3f} {:.3f} {:.3f}\n", kOutputs[y], m.posterior[y][0],
                         m.posterior[y][1], m.posterior[y][2]);
    }
  }
  return out;
}

nlohmann::json RigKnowledgeToJson(const RigKnowledgeReport& report) {
  nlohmann::json modes = nlohmann::json::array(), monitors = nlohmann::json::object();
  for (int a = 0; a < kRigFaultClasses; ++a) {
    modes.push_back({{"class", EnumName(RigFault(a))},
                     {"fmeca_mode", RigFaultFmecaMode(RigFault(a))},
                     {"rate_per_1e6_h", JsonNumber(report.rates[std::size_t(a)])},
                     {"prior", JsonNumber(report.prior[std::size_t(a)])}});
  }
  for (const RigKnowledgeMonitor& m : report.monitors) {
    nlohmann::json post = nlohmann::json::object(), rule = nlohmann::json::object();
    for (std::size_t y = 0; y < m.posterior.size(); ++y) {
      nlohmann::json row = nlohmann::json::array();
      for (double v : m.posterior[y]) row.push_back(JsonNumber(v));
      post[kOutputs[y]] = row;
      rule[kOutputs[y]] = EnumName(RigFault(m.map_rule[y]));
    }
    monitors[m.name] = {{"posterior", post},
                        {"map_rule", rule},
                        {"classifier_prior_weighted_accuracy", JsonNumber(m.classifier_accuracy)},
                        {"map_prior_weighted_accuracy", JsonNumber(m.map_accuracy)}};
  }
  return {{"likelihood", report.likelihood}, {"modes", modes}, {"monitors", monitors}};
}

}  // namespace emaphm::validation
