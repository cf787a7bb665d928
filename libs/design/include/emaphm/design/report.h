#pragma once
// One `design analyze` run: which analyses, with which overrides of the model's settings
// (RunAnalyses), and its results rendered as readable tables, CSV or JSON (schema in
// docs/design-model.md; the JSON object itself is in report_json.h).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

/// The results of one `design analyze` run; absent analyses were not requested.
struct DesignReport {
  std::optional<CriticalityResult> criticality;
  std::optional<ReliabilityResult> reliability;
  std::vector<ReachabilityResult> reachability;
  std::optional<DiagnosabilityResult> diagnosability;
  std::optional<CoverageResult> coverage;
  std::optional<TradeResult> trade;
};

enum class Analysis {
  kCriticality,
  kReliability,
  kReachability,
  kDiagnosability,
  kCoverage,
  kTrade
};
constexpr auto EnumNames(Analysis) {
  using A = Analysis;
  return std::array{
      EnumEntry{A::kCriticality, "criticality"},   EnumEntry{A::kReliability, "reliability"},
      EnumEntry{A::kReachability, "reachability"}, EnumEntry{A::kDiagnosability, "diagnosability"},
      EnumEntry{A::kCoverage, "coverage"},         EnumEntry{A::kTrade, "trade"}};
}

/// What to run, and the settings that override the model's (`design analyze` options).
struct AnalysisRequest {
  std::vector<Analysis> analyses;    ///< empty = all
  std::vector<std::string> targets;  ///< reachability; empty = every high-risk failure mode
  double operating_time_h = 0;       ///< criticality t [h]; 0 = the model's
  double horizon_h = 0;              ///< reliability horizon [h]; 0 = the model's
  int steps = 0;                     ///< reliability grid steps; 0 = the model's
  double lead_time_h = 0;            ///< required prognostic lead time [h]; 0 = the model's
  double budget_cost = -1;           ///< trade-study cost budget; < 0 = the model's (0 = none)
  double budget_weight_kg = -1;      ///< trade-study weight budget [kg]; < 0 = the model's
  double weight_false_alarm = -1;    ///< trade-study false-alarm penalty; < 0 = the model's
  TradeMethod method = TradeMethod::kAuto;
  bool lazy_greedy = true;       ///< CELF lazy gains in the greedy trade study
  bool sensors_as_tests = true;  ///< a fitted sensor's own threshold check counts as a test

  [[nodiscard]] bool Wants(Analysis a) const;
};

/// Runs the requested analyses in the order criticality, reliability, reachability,
/// diagnosability, coverage, trade (criticality is computed, but not reported, when coverage
/// or the default reachability targets need it). Throws InputError naming the setting when an
/// override makes an analysis's options invalid.
[[nodiscard]] DesignReport RunAnalyses(const CompiledModel& m, const AnalysisRequest& request);

enum class ReportFormat { kTable, kJson, kCsv };
constexpr auto EnumNames(ReportFormat) {
  return std::array{EnumEntry{ReportFormat::kTable, "table"},
                    EnumEntry{ReportFormat::kJson, "json"}, EnumEntry{ReportFormat::kCsv, "csv"}};
}

[[nodiscard]] std::string RenderTable(const CompiledModel& m, const DesignReport& r);
/// One CSV table per analysis; with several analyses, each table is preceded by a line
/// "# <analysis>" and separated by a blank line.
[[nodiscard]] std::string RenderCsv(const CompiledModel& m, const DesignReport& r);
/// The JSON of report_json.h as text: indented by 2, with a final newline.
[[nodiscard]] std::string RenderJson(const CompiledModel& m, const DesignReport& r);
[[nodiscard]] std::string Render(const CompiledModel& m, const DesignReport& r, ReportFormat f);

}  // namespace emaphm::design
