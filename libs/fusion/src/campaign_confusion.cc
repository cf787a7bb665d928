#include "emaphm/fusion/campaign_confusion.h"

#include <fmt/format.h>

#include <algorithm>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"

namespace emaphm::fusion {

CampaignConfusion ReadCampaignConfusion(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  const auto bad = [&](const std::string& key, const std::string& why) {
    return InputError(fmt::format("{}: {}: {}", path, key, why));
  };
  if (!j.is_object() || j.value("kind", "") != "emaphm.campaign_summary") {
    throw bad("kind", "expected a campaign summary (emaphm campaign summary --json)");
  }
  const auto it = j.find("confusion");
  if (it == j.end() || !it->is_object()) throw bad("confusion", "missing");
  const nlohmann::json& c = *it;
  CampaignConfusion out;
  try {
    const auto rows = c.at("rows").get<std::vector<std::string>>();
    out.table.outputs = c.at("columns").get<std::vector<std::string>>();
    const auto counts = c.at("counts").get<std::vector<std::vector<double>>>();
    if (counts.size() != rows.size()) throw bad("confusion.counts", "one row per mode expected");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r] == "healthy") continue;
      if (counts[r].size() != out.table.outputs.size()) {
        throw bad("confusion.counts", fmt::format("row '{}': one count per column expected", rows[r]));
      }
      out.table.modes.push_back(rows[r]);
      out.table.counts.push_back(counts[r]);
      std::string linked;
      if (const auto m = j.find("failure_modes"); m != j.end() && m->contains(rows[r])) {
        const nlohmann::json& mode = (*m)[rows[r]];
        if (mode.contains("output") && mode["output"].is_string()) linked = mode["output"];
      }
      out.linked_output.push_back(linked);
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad("confusion", e.what());
  }
  if (out.table.modes.empty()) throw bad("confusion.rows", "no failure mode was inserted");
  return out;
}

std::vector<int> LinkedOutputRule(const CampaignConfusion& c) {
  std::vector<int> rule(c.table.outputs.size(), -1);
  for (std::size_t y = 0; y < rule.size(); ++y) {
    int linked = -1, n = 0;
    for (std::size_t m = 0; m < c.linked_output.size(); ++m) {
      if (!c.linked_output[m].empty() && c.linked_output[m] == c.table.outputs[y]) {
        linked = int(m);
        ++n;
      }
    }
    if (n == 1 && c.table.outputs[y] != "none") rule[y] = linked;
  }
  return rule;
}

}  // namespace emaphm::fusion

namespace emaphm::fusion {

namespace {

// `t` with its columns in the order of `outputs` (a column `t` lacks: zero counts) and its rows in
// the order of `modes` (a row `t` lacks: zero counts).
ConfusionTable Aligned(const ConfusionTable& t, const std::vector<std::string>& modes,
                       const std::vector<std::string>& outputs) {
  ConfusionTable a;
  a.modes = modes;
  a.outputs = outputs;
  a.counts.assign(modes.size(), std::vector<double>(outputs.size(), 0.0));
  for (std::size_t r = 0; r < t.modes.size(); ++r) {
    const auto row = std::find(modes.begin(), modes.end(), t.modes[r]);
    if (row == modes.end()) continue;
    for (std::size_t y = 0; y < t.outputs.size(); ++y) {
      const auto col = std::find(outputs.begin(), outputs.end(), t.outputs[y]);
      a.counts[std::size_t(row - modes.begin())][std::size_t(col - outputs.begin())] =
          t.counts[r][y];
    }
  }
  return a;
}

}  // namespace

CampaignFusion FuseCampaign(const CampaignConfusion& c, const std::vector<double>& rates,
                            const PosteriorOptions& options, const CampaignConfusion* score) {
  std::vector<std::string> outputs = c.table.outputs;
  if (score != nullptr) {
    for (const std::string& m : score->table.modes) {
      if (std::find(c.table.modes.begin(), c.table.modes.end(), m) == c.table.modes.end()) {
        throw InputError(fmt::format(
            "the scoring campaign inserts failure mode '{}', which the likelihood campaign does "
            "not: both must be the same campaign on other seeds",
            m));
      }
    }
    for (const std::string& y : score->table.outputs) {
      if (std::find(outputs.begin(), outputs.end(), y) == outputs.end()) outputs.push_back(y);
    }
  }
  CampaignConfusion lc = c;
  lc.table = Aligned(c.table, c.table.modes, outputs);
  const ModePosterior p(lc.table, rates, options);
  CampaignFusion f;
  f.modes = lc.table.modes;
  f.outputs = outputs;
  f.rates = rates;
  f.prior = p.prior();
  for (int y = 0; y < p.outputs(); ++y) f.posterior.push_back(p.Posterior(y));
  f.linked_rule = LinkedOutputRule(lc);
  f.map_rule = p.MapRule();
  std::vector<int> map_detected = f.map_rule;
  for (std::size_t y = 0; y < f.outputs.size(); ++y) {
    if (f.outputs[y] == "none") map_detected[y] = -1;  // an undetected run is not isolated
  }
  f.linked_accuracy = PriorWeightedAccuracy(lc.table, f.prior, f.linked_rule);
  f.map_accuracy = PriorWeightedAccuracy(lc.table, f.prior, map_detected);
  if (score != nullptr) {
    const ConfusionTable st = Aligned(score->table, f.modes, outputs);
    f.scored = true;
    f.score_linked_accuracy = PriorWeightedAccuracy(st, f.prior, f.linked_rule);
    f.score_map_accuracy = PriorWeightedAccuracy(st, f.prior, map_detected);
  }
  return f;
}

std::string FormatCampaignFusion(const CampaignFusion& f) {
  const auto name = [&](int m) { return m < 0 ? std::string("-") : f.modes[std::size_t(m)]; };
  std::string out = "Priors (FMECA mode rates per 10^6 h):\n";
  for (std::size_t m = 0; m < f.modes.size(); ++m) {
    out += fmt::format("  {:<28} {:>8.3g}  P = {:.3f}\n", f.modes[m], f.rates[m], f.prior[m]);
  }
  out += "Per output: the diagnosis' linked mode, the MAP mode and its posterior, the runner-up:\n";
  for (std::size_t y = 0; y < f.outputs.size(); ++y) {
    const std::vector<double>& p = f.posterior[y];
    int second = -1;
    for (std::size_t m = 0; m < p.size(); ++m) {
      if (int(m) != f.map_rule[y] && (second < 0 || p[m] > p[std::size_t(second)])) second = int(m);
    }
    out += fmt::format("  {:<16} linked {:<24} MAP {:<24} {:.3f}", f.outputs[y],
                       name(f.linked_rule[y]), name(f.map_rule[y]),
                       p[std::size_t(f.map_rule[y])]);
    if (second >= 0) out += fmt::format("  next {} {:.3f}", name(second), p[std::size_t(second)]);
    out += "\n";
  }
  out += fmt::format(
      "Prior-weighted probability of detection and correct isolation: linked outputs {:.1f} %, "
      "MAP posterior {:.1f} %\n",
      100.0 * f.linked_accuracy, 100.0 * f.map_accuracy);
  if (f.scored) {
    out += fmt::format(
        "The same rules on the scoring campaign (held out): linked outputs {:.1f} %, MAP posterior "
        "{:.1f} %\n",
        100.0 * f.score_linked_accuracy, 100.0 * f.score_map_accuracy);
  }
  return out;
}

nlohmann::json CampaignFusionToJson(const CampaignFusion& f) {
  nlohmann::json modes = nlohmann::json::object(), outputs = nlohmann::json::object();
  for (std::size_t m = 0; m < f.modes.size(); ++m) {
    modes[f.modes[m]] = {{"rate_per_1e6_h", JsonNumber(f.rates[m])}, {"prior", JsonNumber(f.prior[m])}};
  }
  const auto name = [&](int m) {
    return m < 0 ? nlohmann::json(nullptr) : nlohmann::json(f.modes[std::size_t(m)]);
  };
  for (std::size_t y = 0; y < f.outputs.size(); ++y) {
    nlohmann::json post = nlohmann::json::object();
    for (std::size_t m = 0; m < f.modes.size(); ++m) post[f.modes[m]] = JsonNumber(f.posterior[y][m]);
    outputs[f.outputs[y]] = {{"posterior", post},
                             {"linked_mode", name(f.linked_rule[y])},
                             {"map_mode", name(f.map_rule[y])}};
  }
  nlohmann::json j = {{"kind", "emaphm.fusion_posterior"},
                      {"modes", modes},
                      {"outputs", outputs},
                      {"linked_prior_weighted_accuracy", JsonNumber(f.linked_accuracy)},
                      {"map_prior_weighted_accuracy", JsonNumber(f.map_accuracy)}};
  if (f.scored) {
    j["held_out"] = {{"linked_prior_weighted_accuracy", JsonNumber(f.score_linked_accuracy)},
                     {"map_prior_weighted_accuracy", JsonNumber(f.score_map_accuracy)}};
  }
  return j;
}

}  // namespace emaphm::fusion
