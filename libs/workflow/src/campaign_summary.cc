#include "emaphm/workflow/campaign_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "emaphm/core/json.h"
#include "emaphm/diagnosis/detection.h"
#include "emaphm/workflow/campaign_store.h"

namespace emaphm::workflow {

namespace {

// Accumulates the runs of one group.
struct Group {
  int64_t runs = 0, scored = 0, detected = 0, isolated = 0, isolated_unique = 0;
  std::vector<double> delays, isolation_delays, errors;
  void Add(const RunRecord& r) {
    ++runs;
    if (r.status != RunStatus::kOk) return;
    ++scored;
    if (r.detected) {
      ++detected;
      delays.push_back(r.detection_delay_s);
    }
    if (r.isolated_correct) ++isolated;
    if (r.isolated_correct && r.isolated_output == r.expected_output) ++isolated_unique;
    if (std::isfinite(r.isolation_delay_s)) isolation_delays.push_back(r.isolation_delay_s);
    if (std::isfinite(r.estimated_severity) && std::isfinite(r.truth_severity)) {
      errors.push_back(r.estimated_severity - r.truth_severity);
    }
  }
  [[nodiscard]] DetectionFigures Figures() const {
    DetectionFigures f;
    f.runs = runs;
    f.scored = scored;
    f.detected = detected;
    f.isolated = isolated;
    f.isolated_unique = isolated_unique;
    f.unique_isolation_probability =
        scored > 0 ? static_cast<double>(isolated_unique) / scored : std::nan("");
    f.detection_probability = scored > 0 ? static_cast<double>(detected) / scored : std::nan("");
    f.isolation_probability = scored > 0 ? static_cast<double>(isolated) / scored : std::nan("");
    f.detection_interval = WilsonInterval(detected, scored);
    f.isolation_interval = WilsonInterval(isolated, scored);
    f.median_delay_s = Quantile(delays, 0.5);
    f.p90_delay_s = Quantile(delays, 0.9);
    f.median_isolation_s = Quantile(isolation_delays, 0.5);
    f.severity_estimates = static_cast<int64_t>(errors.size());
    double sq = 0.0, sum = 0.0;
    for (const double e : errors) {
      sq += e * e;
      sum += e;
    }
    const auto n = static_cast<double>(errors.size());
    f.severity_rmse = errors.empty() ? std::nan("") : std::sqrt(sq / n);
    f.severity_bias = errors.empty() ? std::nan("") : sum / n;
    return f;
  }
};

struct HealthyGroup {
  HealthyFigures f;
  void Add(const RunRecord& r) {
    ++f.runs;
    if (r.status != RunStatus::kOk) return;
    ++f.scored;
    f.false_alarms += r.false_alarms;
    if (r.false_alarms > 0) ++f.runs_with_alarm;
    f.hours += r.fault_free_s / 3600.0;
  }
  [[nodiscard]] HealthyFigures Figures() const {
    HealthyFigures out = f;
    out.rate_per_h = f.hours > 0 ? static_cast<double>(f.false_alarms) / f.hours : std::nan("");
    out.rate_upper_95_per_h = f.hours > 0 ? PoissonUpperBound(f.false_alarms, 0.95) / f.hours : std::nan("");
    return out;
  }
};

nlohmann::json FiguresJson(const DetectionFigures& f) {
  const nlohmann::json d = {JsonNumber(f.detection_interval[0]), JsonNumber(f.detection_interval[1])};
  const nlohmann::json i = {JsonNumber(f.isolation_interval[0]), JsonNumber(f.isolation_interval[1])};
  return {{"runs", f.runs},
          {"runs_scored", f.scored},
          {"detected", f.detected},
          {"detection_probability", JsonNumber(f.detection_probability)},
          {"detection_interval", d},
          {"false_negative_rate", JsonNumber(1.0 - f.detection_probability)},
          {"isolation_probability", JsonNumber(f.isolation_probability)},
          {"isolation_interval", i},
          {"unique_isolation_probability", JsonNumber(f.unique_isolation_probability)},
          {"median_delay_s", JsonNumber(f.median_delay_s)},
          {"p90_delay_s", JsonNumber(f.p90_delay_s)},
          {"median_time_to_isolate_s", JsonNumber(f.median_isolation_s)},
          {"severity_rmse", JsonNumber(f.severity_rmse)},
          {"severity_bias", JsonNumber(f.severity_bias)},
          {"severity_estimates", f.severity_estimates}};
}

nlohmann::json HealthyJson(const HealthyFigures& h) {
  return {{"runs", h.runs},
          {"runs_scored", h.scored},
          {"hours", h.hours},
          {"false_alarms", h.false_alarms},
          {"false_positive_runs", h.runs_with_alarm},
          {"false_positive_rate",
           JsonNumber(h.scored > 0 ? static_cast<double>(h.runs_with_alarm) / h.scored : NAN)},
          {"false_alarm_rate_per_h", JsonNumber(h.rate_per_h)},
          {"false_alarm_rate_upper_95_per_h", JsonNumber(h.rate_upper_95_per_h)}};
}

std::string Pct(double p) { return std::isfinite(p) ? fmt::format("{:.1f}", 100.0 * p) : "-"; }
std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "-"; }

}  // namespace

CampaignSummary SummarizeCampaign(const std::vector<RunRecord>& runs,
                                  const std::vector<DiagnosisOutputLink>& outputs) {
  CampaignSummary s;
  s.stored = static_cast<int64_t>(runs.size());
  std::vector<std::string> order;
  std::map<std::string, Group> all;
  std::map<std::string, std::map<double, Group>> levels;
  std::map<std::string, std::map<std::string, Group>> envelope;
  HealthyGroup healthy;
  std::map<std::string, HealthyGroup> healthy_env;
  s.confusion_columns = {"none"};
  for (const auto& e : EnumNames(diagnosis::Mode{})) s.confusion_columns.emplace_back(e.name);
  // Ambiguity groups ("a+b") get their own columns after the single outputs, in name order.
  std::set<std::string> groups;
  for (const RunRecord& r : runs) {
    if (r.isolated_output.find('+') != std::string::npos) groups.insert(r.isolated_output);
  }
  for (const std::string& g : groups) s.confusion_columns.push_back(g);
  std::map<std::string, std::vector<int64_t>> confusion;
  const auto column = [&](const std::string& out) {
    const auto it = std::find(s.confusion_columns.begin(), s.confusion_columns.end(), out);
    return static_cast<std::size_t>(it - s.confusion_columns.begin());
  };
  for (const RunRecord& r : runs) {
    ++s.by_status[std::string(EnumName(r.status))];
    const std::string row = r.run.failure_mode.empty() ? "healthy" : r.run.failure_mode;
    if (r.run.failure_mode.empty()) {
      healthy.Add(r);
      healthy_env[r.envelope].Add(r);
    } else {
      if (all.count(row) == 0) order.push_back(row);
      all[row].Add(r);
      levels[row][r.run.severity].Add(r);
      envelope[row][r.envelope].Add(r);
    }
    if (r.status != RunStatus::kOk) continue;
    auto& counts = confusion[row];
    counts.resize(s.confusion_columns.size(), 0);
    std::string predicted = r.isolated_output;
    if (r.run.failure_mode.empty()) {  // healthy: the most confident alarm, if any
      const Detection* best = nullptr;
      for (const Detection& d : r.detections) {
        if (best == nullptr || d.confidence > best->confidence) best = &d;
      }
      predicted = best == nullptr ? "none" : best->output;
    }
    const std::size_t c = column(predicted);
    if (c < counts.size()) ++counts[c];
  }
  for (const std::string& id : order) {
    ModeSummary m;
    m.id = id;
    if (const DiagnosisOutputLink* l = FindOutputFor(outputs, id)) {
      m.output = l->output;
      m.algorithm = l->algorithm;
    }
    m.all = all[id].Figures();
    for (const auto& [sev, g] : levels[id]) m.levels.emplace_back(sev, g.Figures());
    for (const auto& [env, g] : envelope[id]) m.by_envelope[env] = g.Figures();
    s.modes.push_back(std::move(m));
    s.confusion_rows.push_back(id);
  }
  s.healthy = healthy.Figures();
  for (const auto& [env, g] : healthy_env) s.healthy_by_envelope[env] = g.Figures();
  if (healthy.f.runs > 0) s.confusion_rows.emplace_back("healthy");
  for (const std::string& row : s.confusion_rows) {
    auto counts = confusion[row];
    counts.resize(s.confusion_columns.size(), 0);
    s.confusion.push_back(counts);
  }
  for (const DiagnosisOutputLink& l : outputs) {
    if (l.algorithm.empty()) continue;
    Group pooled;
    CampaignSummary::AlgorithmFigures a;
    for (const RunRecord& r : runs) {
      if (std::find(l.failure_modes.begin(), l.failure_modes.end(), r.run.failure_mode) !=
          l.failure_modes.end()) {
        pooled.Add(r);
      }
    }
    a.failure_modes = l.failure_modes;
    a.detection = pooled.Figures();
    s.algorithms[l.algorithm] = a;
  }
  return s;
}

CampaignSummary SummarizeStore(const std::string& store_path) {
  const CampaignStore store = CampaignStore::OpenReadOnly(store_path);
  CampaignSummary s = SummarizeCampaign(store.ReadRuns(), store.Outputs());
  s.name = store.Meta("name");
  s.spec_hash = store.Meta("spec_hash");
  const std::string planned = store.Meta("planned_runs");
  s.planned = planned.empty() ? 0 : std::stoll(planned);
  return s;
}

nlohmann::json CampaignSummaryToJson(const CampaignSummary& s) {
  nlohmann::json modes = nlohmann::json::object(), env = nlohmann::json::object();
  for (const ModeSummary& m : s.modes) {
    nlohmann::json j = FiguresJson(m.all);
    j["output"] = m.output;
    j["algorithm"] = m.algorithm;
    nlohmann::json levels = nlohmann::json::array();
    for (const auto& [sev, f] : m.levels) {
      nlohmann::json l = FiguresJson(f);
      l["severity"] = sev;
      levels.push_back(l);
    }
    j["levels"] = levels;
    modes[m.id] = j;
    for (const auto& [e, f] : m.by_envelope) env[e]["failure_modes"][m.id] = FiguresJson(f);
  }
  for (const auto& [e, h] : s.healthy_by_envelope) env[e]["healthy"] = HealthyJson(h);
  nlohmann::json algorithms = nlohmann::json::object();
  const double fa = s.healthy.rate_per_h;
  for (const auto& [id, a] : s.algorithms) {
    nlohmann::json j = FiguresJson(a.detection);
    j["failure_modes"] = a.failure_modes;
    j["false_alarm_rate_per_h"] = JsonNumber(fa);
    j["false_alarm_rate_upper_95_per_h"] = JsonNumber(s.healthy.rate_upper_95_per_h);
    algorithms[id] = j;
  }
  return {{"kind", "emaphm.campaign_summary"},
          {"campaign", s.name},
          {"spec_hash", s.spec_hash},
          {"runs", {{"planned", s.planned}, {"stored", s.stored}, {"by_status", s.by_status}}},
          {"failure_modes", modes},
          {"healthy", HealthyJson(s.healthy)},
          {"confusion",
           {{"rows", s.confusion_rows}, {"columns", s.confusion_columns}, {"counts", s.confusion}}},
          {"envelope", env},
          {"algorithms", algorithms}};
}

std::string CampaignSummaryTable(const CampaignSummary& s) {
  std::string o = fmt::format("campaign {} ({} of {} runs stored", s.name, s.stored, s.planned);
  for (const auto& [status, n] : s.by_status) o += fmt::format(", {} {}", n, status);
  o += ")\n";
  o += fmt::format("{:<28} {:>10} {:>5} {:>7} {:>15} {:>7} {:>7} {:>8} {:>8} {:>9} {:>9}\n",
                   "failure mode", "severity", "runs", "Pd %", "95% interval", "Piso %",
                   "alone %", "TTD med", "TTD p90", "sev RMSE", "sev bias");
  const auto line = [&o](const std::string& name, const std::string& sev, const DetectionFigures& f) {
    o += fmt::format("{:<28} {:>10} {:>5} {:>7} {:>15} {:>7} {:>7} {:>8} {:>8} {:>9} {:>9}\n", name, sev,
                     f.scored, Pct(f.detection_probability),
                     fmt::format("[{}, {}]", Pct(f.detection_interval[0]),
                                 Pct(f.detection_interval[1])),
                     Pct(f.isolation_probability), Pct(f.unique_isolation_probability),
                     Num(f.median_delay_s), Num(f.p90_delay_s),
                     Num(f.severity_rmse), Num(f.severity_bias));
  };
  for (const ModeSummary& m : s.modes) {
    line(m.id, "all", m.all);
    for (const auto& [sev, f] : m.levels) line("", Num(sev), f);
  }
  const HealthyFigures& h = s.healthy;
  o += fmt::format(
      "healthy: {} runs, {:.3g} h, {} false alarms: {} per h (95% upper bound {} per h)\n",
      h.scored, h.hours, h.false_alarms, Num(h.rate_per_h), Num(h.rate_upper_95_per_h));
  o += "confusion (rows inserted, columns isolated):";
  for (const auto& c : s.confusion_columns) o += " " + c;
  o += "\n";
  for (std::size_t i = 0; i < s.confusion_rows.size(); ++i) {
    o += fmt::format("  {:<28}", s.confusion_rows[i]);
    for (const int64_t n : s.confusion[i]) o += fmt::format(" {:>6}", n);
    o += "\n";
  }
  return o;
}

}  // namespace emaphm::workflow
