// The `analysis:` settings of a design model (docs/design-model.md, "Settings").
#include <cmath>

#include "model_fields.h"

namespace emaphm::design::detail {

namespace {

/// Occurrence levels, most frequent first, with decreasing lower limits ending at 0.
void ParseOccurrence(const Node& o, ModelSettings* s) {
  o.CheckKeys({"method", "levels"});
  if (auto m = o.Optional("method")) s->occurrence_method = m->AsEnum<OccurrenceMethod>();
  auto lv = o.Optional("levels");
  if (!lv) return;
  double previous = INFINITY;
  for (const Node& item : lv->Items()) {
    item.CheckKeys({"name", "label", "min"});
    OccurrenceLevel level;
    level.name = item.Require<std::string>("name");
    level.label = item.Get<std::string>("label", level.name);
    const Node mn = item.Child("min");
    level.min = mn.As<double>();
    if (!(level.min >= 0) || !(level.min < previous)) {
      throw mn.Error("levels must be listed most frequent first with decreasing min >= 0");
    }
    previous = level.min;
    s->levels.push_back(level);
  }
  if (s->levels.empty()) throw lv->Error("at least one occurrence level is needed");
  if (s->levels.back().min != 0.0) {
    throw lv->Error("the last (least frequent) level must have min: 0");
  }
}

/// Rows "1".."4" (severity), one region per occurrence level.
void ParseRiskMatrix(const Node& r, ModelSettings* s) {
  r.CheckKeys({"1", "2", "3", "4"});
  s->risk.assign(4, {});
  for (int sev = 1; sev <= 4; ++sev) {
    const Node row = r.Child(std::to_string(sev));
    for (const Node& cell : row.Items()) s->risk[sev - 1].push_back(cell.AsEnum<RiskRegion>());
    if (sev > 1 && s->risk[sev - 1].size() != s->risk[0].size()) {
      throw row.Error("every severity row needs one region per occurrence level");
    }
  }
}

void ParseCriticality(const Node& c, ModelSettings* s) {
  c.CheckKeys({"operating_time_h", "reference_time_h", "occurrence", "risk_matrix"});
  if (c.Has("operating_time_h")) s->operating_time_h = c.RequirePositive("operating_time_h");
  if (c.Has("reference_time_h")) s->reference_time_h = c.RequirePositive("reference_time_h");
  if (auto o = c.Optional("occurrence")) ParseOccurrence(*o, s);
  if (auto r = c.Optional("risk_matrix")) ParseRiskMatrix(*r, s);
}

void ParseReliability(const Node& r, ModelSettings* s) {
  r.CheckKeys({"horizon_h", "steps"});
  if (r.Has("horizon_h")) s->reliability_horizon_h = r.RequirePositive("horizon_h");
  if (auto st = r.Optional("steps")) {
    s->reliability_steps = st->As<int>();
    if (s->reliability_steps < 1 || s->reliability_steps > 10000) {
      throw st->Error("steps must be in [1, 10000]");
    }
  }
}

void ParseThresholds(const Node& t, double* ok, double* warning) {
  t.CheckKeys({"ok", "warning"});
  *ok = t.RequireInRange("ok", 0.0, 1.0);
  *warning = t.RequireInRange("warning", 0.0, 1.0);
  if (!(*warning <= *ok)) throw t.Child("warning").Error("warning threshold must be <= ok");
}

void ParseCoverage(const Node& c, ModelSettings* s) {
  c.CheckKeys({"required_lead_time_h", "critical", "other"});
  if (c.Has("required_lead_time_h")) {
    s->required_lead_time_h = c.RequirePositive("required_lead_time_h");
  }
  if (auto t = c.Optional("critical")) ParseThresholds(*t, &s->critical_ok, &s->critical_warning);
  if (auto t = c.Optional("other")) ParseThresholds(*t, &s->other_ok, &s->other_warning);
}

void ParseTrade(const Node& t, ModelSettings* s) {
  t.CheckKeys({"budget_cost", "budget_weight_kg", "weights"});
  s->budget_cost = NonNegative(t, "budget_cost", 0.0);
  s->budget_weight_kg = NonNegative(t, "budget_weight_kg", 0.0);
  if (auto w = t.Optional("weights")) {
    w->CheckKeys({"detection", "isolation", "coverage", "false_alarm"});
    s->weight_detection = NonNegative(*w, "detection", s->weight_detection);
    s->weight_isolation = NonNegative(*w, "isolation", s->weight_isolation);
    s->weight_coverage = NonNegative(*w, "coverage", s->weight_coverage);
    s->weight_false_alarm = NonNegative(*w, "false_alarm", s->weight_false_alarm);
  }
}

}  // namespace

void ParseSettings(const Node& n, ModelSettings* s) {
  n.CheckKeys({"criticality", "reliability", "coverage", "trade"});
  if (auto c = n.Optional("criticality")) ParseCriticality(*c, s);
  if (auto r = n.Optional("reliability")) ParseReliability(*r, s);
  if (auto c = n.Optional("coverage")) ParseCoverage(*c, s);
  if (auto t = n.Optional("trade")) ParseTrade(*t, s);
}

}  // namespace emaphm::design::detail
