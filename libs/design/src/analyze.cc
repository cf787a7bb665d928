// RunAnalyses: the analyses of one `design analyze` run with the request's overrides.
#include <algorithm>

#include "emaphm/design/report.h"

namespace emaphm::design {

namespace {

/// Bad input in an override: the message names the setting (or option) it came from.
void Check(bool ok, const std::string& error, const char* setting) {
  if (!ok) throw InputError(SourceMark{}, setting, error);
}

TradeOptions TradeOptionsFor(const ModelSettings& s, const AnalysisRequest& q) {
  TradeOptions o = TradeOptions::FromModel(s);
  if (q.budget_cost >= 0) o.budget_cost = q.budget_cost;
  if (q.budget_weight_kg >= 0) o.budget_weight_kg = q.budget_weight_kg;
  if (q.weight_false_alarm >= 0) o.weight_false_alarm = q.weight_false_alarm;
  if (q.lead_time_h > 0) o.required_lead_time_h = q.lead_time_h;
  o.method = q.method;
  o.lazy_greedy = q.lazy_greedy;
  o.sensors_as_tests = q.sensors_as_tests;
  return o;
}

}  // namespace

bool AnalysisRequest::Wants(Analysis a) const {
  return analyses.empty() || std::find(analyses.begin(), analyses.end(), a) != analyses.end();
}

DesignReport RunAnalyses(const CompiledModel& m, const AnalysisRequest& q) {
  const ModelSettings& s = m.model.settings;
  std::string error;
  DesignReport report;
  CriticalityOptions copt = CriticalityOptions::FromModel(s);
  if (q.operating_time_h > 0) copt.operating_time_h = q.operating_time_h;
  Check(copt.IsValid(&error), error, "analysis.criticality");
  const bool need_crit = q.Wants(Analysis::kCriticality) || q.Wants(Analysis::kCoverage) ||
                         (q.Wants(Analysis::kReachability) && q.targets.empty());
  if (need_crit) report.criticality = AnalyzeCriticality(m, copt);
  if (q.Wants(Analysis::kReliability)) {
    ModelSettings rs = s;
    if (q.horizon_h > 0) rs.reliability_horizon_h = q.horizon_h;
    if (q.steps > 0) rs.reliability_steps = q.steps;
    const ReliabilityOptions ropt = ReliabilityOptions::FromModel(rs);
    Check(ropt.IsValid(&error), error, "--horizon");
    report.reliability = AnalyzeReliability(m, ropt);
  }
  if (q.Wants(Analysis::kReachability)) {
    std::vector<std::string> targets = q.targets;
    if (targets.empty()) {
      for (int32_t i : report.criticality->high_risk) targets.push_back(m.node_id(i));
    }
    for (const std::string& t : targets) report.reachability.push_back(AnalyzeReachability(m, {t}));
  }
  if (q.Wants(Analysis::kDiagnosability)) {
    DiagnosabilityOptions dopt;
    dopt.sensors_as_tests = q.sensors_as_tests;
    report.diagnosability = AnalyzeDiagnosability(m, dopt);
  }
  if (q.Wants(Analysis::kCoverage)) {
    CoverageOptions vopt = CoverageOptions::FromModel(s);
    if (q.lead_time_h > 0) vopt.required_lead_time_h = q.lead_time_h;
    Check(vopt.IsValid(m, &error), error, "analysis.coverage");
    report.coverage = AnalyzeCoverage(m, *report.criticality, vopt);
  }
  if (q.Wants(Analysis::kTrade)) {
    const TradeOptions topt = TradeOptionsFor(s, q);
    Check(topt.IsValid(&error), error, "--budget-cost");
    report.trade = AnalyzeTrade(m, topt);
  }
  // Only the analyses asked for are reported (criticality may have been computed as an input).
  if (!q.Wants(Analysis::kCriticality)) report.criticality.reset();
  return report;
}

std::string Render(const CompiledModel& m, const DesignReport& r, ReportFormat f) {
  switch (f) {
    case ReportFormat::kJson:
      return RenderJson(m, r);
    case ReportFormat::kCsv:
      return RenderCsv(m, r);
    case ReportFormat::kTable:
      break;
  }
  return RenderTable(m, r);
}

}  // namespace emaphm::design
