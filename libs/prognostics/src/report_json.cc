#include "emaphm/prognostics/report_json.h"

#include <fmt/format.h>

#include <cmath>

#include "emaphm/core/json.h"

namespace emaphm::prognostics {

namespace dg = emaphm::degradation;

std::string LevelKey(double value) {
  const double tenths = value * 10.0;
  if (std::abs(tenths - std::round(tenths)) < 1e-9) return fmt::format("{:.1f}", value);
  return fmt::format("{}", value);
}

nlohmann::json MetricsToJson(const TrajectoryMetrics& m, const MetricOptions& o) {
  nlohmann::json ra = nlohmann::json::object(), cov = nlohmann::json::object();
  nlohmann::json lambda = nlohmann::json::array(), pass = nlohmann::json::array();
  nlohmann::json probability = nlohmann::json::array(), used = nlohmann::json::array();
  for (const AlphaLambdaPoint& p : m.alpha_lambda) {
    ra[LevelKey(p.lambda)] = JsonNumber(p.relative_accuracy);
    lambda.push_back(p.lambda);
    pass.push_back(p.evaluated ? nlohmann::json(p.pass) : nlohmann::json());
    probability.push_back(p.evaluated ? JsonNumber(p.probability) : nlohmann::json());
    used.push_back(p.evaluated ? JsonNumber(p.prediction_time) : nlohmann::json());
  }
  for (std::size_t c = 0; c < m.coverage.size(); ++c) {
    cov[LevelKey(o.coverage_levels[c])] = JsonNumber(m.coverage[c]);
  }
  return {{"end_of_life_s", JsonNumber(m.end_of_life)},
          {"first_prediction_s", JsonNumber(m.first_prediction)},
          {"predictions", m.predictions},
          {"prognostic_horizon_s", JsonNumber(m.prognostic_horizon)},
          {"prognostic_horizon_fraction", JsonNumber(m.prognostic_horizon_fraction)},
          {"horizon_alpha", o.horizon_alpha},
          {"relative_accuracy", ra},
          {"cumulative_relative_accuracy", JsonNumber(m.cumulative_relative_accuracy)},
          {"cra_weighting", EnumName(o.cra_weighting)},
          {"convergence", JsonNumber(m.convergence)},
          {"convergence_s", JsonNumber(m.convergence_s)},
          {"interval_coverage", cov},
          {"alpha_lambda",
           {{"alpha", o.alpha},
            {"beta", o.beta},
            {"lambda", lambda},
            {"pass", pass},
            {"probability", probability},
            {"prediction_time_s", used}}}};
}

nlohmann::json TrackingToJson(const TrackingResult& result, const PrognosticsConfig& config,
                              const std::optional<double>& truth_end_of_life,
                              const TrajectoryMetrics* metrics) {
  const double lo = 0.5 - 0.5 * config.interval_probability;
  const double hi = 0.5 + 0.5 * config.interval_probability;
  nlohmann::json predictions = nlohmann::json::array();
  for (std::size_t i = 0; i < result.predictions.size(); ++i) {
    const RulPrediction& p = result.predictions[i];
    predictions.push_back({{"time_s", p.time},
                           {"rul_median_s", JsonNumber(p.Median())},
                           {"rul_lower_s", JsonNumber(p.Quantile(lo))},
                           {"rul_upper_s", JsonNumber(p.Quantile(hi))},
                           {"rul_q25_s", JsonNumber(p.Quantile(0.25))},
                           {"rul_q75_s", JsonNumber(p.Quantile(0.75))},
                           {"end_of_life_median_s", JsonNumber(p.time + p.Median())},
                           {"severity_mean", JsonNumber(result.estimates[i].severity_mean)},
                           {"severity_sd", JsonNumber(result.estimates[i].severity_sd)}});
  }
  nlohmann::json j = {{"schema", "emaphm.prognostics.run/1"},
                      {"mechanism", EnumName(config.progression.mechanism)},
                      {"fault_target", dg::FaultTarget(config.progression.mechanism)},
                      {"severity_unit", dg::SeverityUnit(config.progression.mechanism)},
                      {"end_of_life_severity", config.prognoser.end_of_life_severity},
                      {"interval_probability", config.interval_probability},
                      {"predictions", predictions},
                      {"updates", result.updates},
                      {"skipped", result.skipped},
                      {"resamplings", result.resamplings}};
  if (result.predictions.empty()) {
    j["end_of_life_s"] = nullptr;
  } else {
    const RulPrediction& last = result.predictions.back();
    j["end_of_life_s"] = JsonNumber(last.time + last.Median());
    j["end_of_life_lower_s"] = JsonNumber(last.time + last.Quantile(lo));
    j["end_of_life_upper_s"] = JsonNumber(last.time + last.Quantile(hi));
  }
  if (truth_end_of_life) j["truth_end_of_life_s"] = *truth_end_of_life;
  if (metrics != nullptr) j["metrics"] = MetricsToJson(*metrics, config.metrics);
  return j;
}

nlohmann::json EvaluationToJson(const EvaluationSummary& s, const PrognosticsConfig& config) {
  nlohmann::json pass = nlohmann::json::object(), ra = nlohmann::json::object();
  nlohmann::json cov = nlohmann::json::object();
  for (std::size_t l = 0; l < s.lambdas.size(); ++l) {
    pass[LevelKey(s.lambdas[l])] = JsonNumber(s.alpha_lambda_pass_fraction[l]);
    ra[LevelKey(s.lambdas[l])] = JsonNumber(s.relative_accuracy_median[l]);
  }
  for (std::size_t c = 0; c < s.coverage_levels.size(); ++c) {
    cov[LevelKey(s.coverage_levels[c])] = JsonNumber(s.interval_coverage[c]);
  }
  nlohmann::json per_run = nlohmann::json::array();
  for (const RunEvaluation& r : s.per_run) {
    nlohmann::json pr = {
        {"seed", r.seed}, {"end_of_life_s", JsonNumber(r.end_of_life)}, {"evaluated", r.evaluated}};
    if (r.evaluated) pr["metrics"] = MetricsToJson(r.metrics, config.metrics);
    per_run.push_back(pr);
  }
  return {
      {"schema", "emaphm.prognostics.evaluation/1"},
      {"source", "synthetic-law trajectories"},
      {"mechanism", EnumName(config.progression.mechanism)},
      {"runs", s.runs},
      {"evaluated_runs", s.evaluated},
      {"alpha", config.metrics.alpha},
      {"beta", config.metrics.beta},
      {"alpha_lambda_pass_fraction", pass},
      {"relative_accuracy_median", ra},
      {"interval_coverage", cov},
      {"prognostic_horizon_fraction_median", JsonNumber(s.prognostic_horizon_fraction_median)},
      {"cumulative_relative_accuracy_median", JsonNumber(s.cumulative_relative_accuracy_median)},
      {"convergence_median", JsonNumber(s.convergence_median)},
      {"per_run", per_run}};
}

}  // namespace emaphm::prognostics
