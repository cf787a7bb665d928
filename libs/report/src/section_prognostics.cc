// Prognostics sections: `emaphm prognose run --summary-json` (schema emaphm.prognostics.run/1)
// and `emaphm prognose evaluate --json` (schema emaphm.prognostics.evaluation/1); fields in
// docs/prognostics.md §5.
//
// Run figures: the RUL cone (median and interval of every prediction against time, with the
// true RUL and its ±alpha band when the truth end of life is known); the alpha-lambda plot
// (probability mass of the prediction inside the alpha band at each lambda, against beta); the
// tracked severity with ±2σ against the end-of-life threshold.
// Evaluation figures: the alpha-lambda pass fraction and the median relative accuracy against
// lambda; the empirical coverage of the RUL intervals against their nominal probability.
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "emaphm/core/error.h"
#include "section.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace prognostics_section {

constexpr const char* kRunSchema = "emaphm.prognostics.run/";
constexpr const char* kEvaluationSchema = "emaphm.prognostics.evaluation/";
constexpr double kHour = 3600.0;

// Issue 14's targets, shown next to the figures they judge.
constexpr double kTargetAlphaLambdaPass = 0.9;   // fraction of trajectories, lambda = 0.5
constexpr double kTargetRelativeAccuracy = 0.8;  // median RA at lambda = 0.5
constexpr double kTargetCoverageLow = 0.85, kTargetCoverageHigh = 0.95;  // 90 % interval
constexpr double kTargetHorizonFraction = 0.5;  // median prognostic horizon / life

bool HasSchema(const Input& in, const char* prefix) {
  return !in.is_series && in.json.is_object() && StringAt(in.json, "schema").rfind(prefix, 0) == 0;
}

void CheckVersion(const Input& in, const char* prefix) {
  const std::string schema = StringAt(in.json, "schema");
  if (schema != std::string(prefix) + "1") {
    throw InputError(SourceMark{in.path, 0, 0}, "schema",
                     fmt::format("'{}' is not supported (this report reads {}1)", schema, prefix));
  }
}

Role RecogniseRun(const Input& in) {
  return HasSchema(in, kRunSchema) ? Role::kPrimary : Role::kNone;
}
Role RecogniseEvaluation(const Input& in) {
  return HasSchema(in, kEvaluationSchema) ? Role::kPrimary : Role::kNone;
}

// Hours with 4 significant digits, "-" when not finite.
std::string Hours(double seconds) { return Num(seconds / kHour, 4) + " h"; }

Figure RulConeFigure(const nlohmann::json& j, double truth_eol, double alpha) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : Child(j, "predictions")) {
    const double t = NumberAt(p, "time_s");
    nlohmann::json r = {{"t", Number(t / kHour)},
                        {"median", Number(NumberAt(p, "rul_median_s") / kHour)},
                        {"lower", Number(NumberAt(p, "rul_lower_s") / kHour)},
                        {"upper", Number(NumberAt(p, "rul_upper_s") / kHour)}};
    if (std::isfinite(truth_eol)) {
      const double rul = std::max(0.0, truth_eol - t);
      r["truth"] = Number(rul / kHour);
      r["alpha_lo"] = Number((1.0 - alpha) * rul / kHour);
      r["alpha_hi"] = Number((1.0 + alpha) * rul / kHour);
    }
    rows.push_back(r);
  }
  const nlohmann::json x = {{"field", "t"}, {"type", "quantitative"}, {"title", "time [h]"}};
  const double level = NumberAt(j, "interval_probability");
  nlohmann::json layers = nlohmann::json::array();
  if (std::isfinite(truth_eol)) {
    layers.push_back({{"mark", {{"type", "area"}, {"color", "#2ca02c"}, {"opacity", 0.15}}},
                      {"encoding",
                       {{"x", x},
                        {"y", {{"field", "alpha_lo"}, {"type", "quantitative"}}},
                        {"y2", {{"field", "alpha_hi"}}}}}});
    layers.push_back(
        {{"mark", {{"type", "line"}, {"color", "#2ca02c"}, {"strokeDash", {6, 3}}}},
         {"encoding", {{"x", x}, {"y", {{"field", "truth"}, {"type", "quantitative"}}}}}});
  }
  layers.push_back({{"mark", {{"type", "area"}, {"color", "#1f77b4"}, {"opacity", 0.25}}},
                    {"encoding",
                     {{"x", x},
                      {"y", {{"field", "lower"}, {"type", "quantitative"}}},
                      {"y2", {{"field", "upper"}}}}}});
  layers.push_back({{"mark", {{"type", "line"}, {"color", "#1f77b4"}, {"point", true}}},
                    {"encoding",
                     {{"x", x},
                      {"y", {{"field", "median"}, {"type", "quantitative"}, {"title", "RUL [h]"}}},
                      {"tooltip",
                       {{{"field", "t"}, {"title", "time [h]"}},
                        {{"field", "median"}, {"title", "median RUL [h]"}},
                        {{"field", "lower"}, {"title", "lower [h]"}},
                        {{"field", "upper"}, {"title", "upper [h]"}}}}}}});
  Figure f;
  f.slug = "rul-cone";
  f.title = "Remaining useful life";
  f.caption =
      fmt::format("Blue: median RUL of each prediction and its {} interval. {}", Percent(level, 0),
                  std::isfinite(truth_eol)
                      ? fmt::format("Green dashed: the true RUL; green band: ±alpha = ±{} of it.",
                                    Percent(alpha, 0))
                      : std::string("No truth end of life was given, so no alpha band."));
  f.spec = TopLevel(
      {{"width", kWidth}, {"height", 260}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Figure AlphaLambdaFigure(const nlohmann::json& al) {
  nlohmann::json rows = nlohmann::json::array();
  const auto& lambda = Child(al, "lambda");
  const auto& prob = Child(al, "probability");
  const auto& pass = Child(al, "pass");
  for (std::size_t i = 0; i < lambda.size(); ++i) {
    if (i >= prob.size() || !prob[i].is_number()) continue;
    const bool ok = i < pass.size() && pass[i].is_boolean() && pass[i].get<bool>();
    rows.push_back({{"lambda", Number(lambda[i].get<double>())},
                    {"probability", Number(prob[i].get<double>())},
                    {"result", ok ? "pass" : "fail"}});
  }
  const double beta = NumberAt(al, "beta");
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rule"}, {"color", "#888"}, {"strokeDash", {4, 3}}}},
                    {"encoding", {{"y", {{"datum", Number(beta)}}}}}});
  layers.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 70}}},
       {"encoding",
        {{"x",
          {{"field", "lambda"},
           {"type", "quantitative"},
           {"title", "lambda (fraction of life from the first prediction)"},
           {"scale", {{"domain", {0, 1}}}}}},
         {"y",
          {{"field", "probability"},
           {"type", "quantitative"},
           {"title", "probability mass inside ±alpha"},
           {"scale", {{"domain", {0, 1}}}}}},
         {"color",
          {{"field", "result"},
           {"type", "nominal"},
           {"scale", RegionScale({"pass", "fail"})},
           {"title", nullptr}}},
         {"tooltip",
          {{{"field", "lambda"}}, {{"field", "probability"}}, {{"field", "result"}}}}}}});
  Figure f;
  f.slug = "alpha-lambda";
  f.title = "Alpha-lambda";
  f.caption = fmt::format(
      "At each lambda, the share of the RUL distribution inside ±{} of the true RUL; the "
      "prediction passes when it is at least beta = {} (dashed).",
      Percent(NumberAt(al, "alpha"), 0), Num(beta, 3));
  f.spec =
      TopLevel({{"width", 600}, {"height", 220}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Figure SeverityFigure(const nlohmann::json& j) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : Child(j, "predictions")) {
    const double m = NumberAt(p, "severity_mean"), sd = NumberAt(p, "severity_sd");
    rows.push_back({{"t", Number(NumberAt(p, "time_s") / kHour)},
                    {"mean", Number(m)},
                    {"lo", Number(m - 2 * sd)},
                    {"hi", Number(m + 2 * sd)}});
  }
  const nlohmann::json x = {{"field", "t"}, {"type", "quantitative"}, {"title", "time [h]"}};
  const std::string unit = StringAt(j, "severity_unit");
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "area"}, {"opacity", 0.25}, {"color", "#9467bd"}}},
                    {"encoding",
                     {{"x", x},
                      {"y", {{"field", "lo"}, {"type", "quantitative"}}},
                      {"y2", {{"field", "hi"}}}}}});
  layers.push_back(
      {{"mark", {{"type", "line"}, {"color", "#9467bd"}}},
       {"encoding",
        {{"x", x},
         {"y",
          {{"field", "mean"},
           {"type", "quantitative"},
           {"title", unit.empty() ? std::string("severity") : "severity [" + unit + "]"}}}}}});
  layers.push_back(
      {{"mark", {{"type", "rule"}, {"color", "#d62728"}, {"strokeDash", {4, 3}}}},
       {"encoding", {{"y", {{"datum", Number(NumberAt(j, "end_of_life_severity"))}}}}}});
  Figure f;
  f.slug = "severity-track";
  f.title = "Tracked severity";
  f.caption =
      "The prognoser's severity estimate at each prediction with ±2σ; red dashed: the "
      "end-of-life severity.";
  f.spec = TopLevel(
      {{"width", kWidth}, {"height", 200}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Section BuildRun(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  CheckVersion(in, kRunSchema);
  const auto& j = in.json;
  Section s;
  s.title = "Prognostics: " + in.path;
  s.files = {in.path};
  s.key.push_back({"mechanism", StringAt(j, "mechanism")});
  s.key.push_back({"fault target", StringAt(j, "fault_target")});
  s.key.push_back({"predictions", Num(static_cast<double>(Child(j, "predictions").size()), 8)});
  s.key.push_back({"predicted end of life (last prediction)",
                   fmt::format("{} [{}, {}]", Hours(NumberAt(j, "end_of_life_s")),
                               Hours(NumberAt(j, "end_of_life_lower_s")),
                               Hours(NumberAt(j, "end_of_life_upper_s")))});
  const double truth = NumberAt(j, "truth_end_of_life_s");
  if (std::isfinite(truth)) s.key.push_back({"true end of life", Hours(truth)});
  const auto& m = Child(j, "metrics");
  double alpha = NumberAt(Child(m, "alpha_lambda"), "alpha");
  if (!std::isfinite(alpha)) alpha = 0.2;
  if (m.is_object()) {
    const double ra = NumberAt(Child(m, "relative_accuracy"), "0.5");
    s.key.push_back({"relative accuracy at lambda 0.5", Num(ra, 3),
                     ra >= kTargetRelativeAccuracy ? Status::kOk : Status::kFail, ">= 0.8"});
    const double ph = NumberAt(m, "prognostic_horizon_fraction");
    s.key.push_back(
        {"prognostic horizon",
         fmt::format("{} ({} of life)", Hours(NumberAt(m, "prognostic_horizon_s")), Percent(ph, 0)),
         ph >= kTargetHorizonFraction ? Status::kOk : Status::kFail, ">= 50 % of life"});
    s.key.push_back(
        {"cumulative relative accuracy", Num(NumberAt(m, "cumulative_relative_accuracy"), 3)});
    s.key.push_back({"convergence", Num(NumberAt(m, "convergence"), 3)});
  } else {
    s.notes.push_back("no metrics: give `prognose run --truth-eol` to score the predictions");
  }
  if (Child(j, "predictions").empty()) {
    s.notes.push_back(
        "no predictions: the severity series never reached the prognoser's "
        "first-prediction level");
    return s;
  }
  s.figures.push_back(RulConeFigure(j, truth, alpha));
  if (m.is_object()) s.figures.push_back(AlphaLambdaFigure(Child(m, "alpha_lambda")));
  s.figures.push_back(SeverityFigure(j));
  return s;
}

// One row per lambda level of an evaluation object keyed by level ("0.5": value).
nlohmann::json LevelRows(const nlohmann::json& by_level, const char* measure) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [level, v] : by_level.items()) {
    if (!v.is_number()) continue;
    rows.push_back({{"level", Number(std::stod(level))},
                    {"value", Number(v.get<double>())},
                    {"measure", measure}});
  }
  return rows;
}

Figure LambdaFigure(const nlohmann::json& j) {
  nlohmann::json rows =
      LevelRows(Child(j, "alpha_lambda_pass_fraction"), "alpha-lambda pass fraction");
  for (auto& r : LevelRows(Child(j, "relative_accuracy_median"), "median relative accuracy")) {
    rows.push_back(r);
  }
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"mark", {{"type", "line"}, {"point", true}}},
       {"encoding",
        {{"x",
          {{"field", "level"},
           {"type", "quantitative"},
           {"title", "lambda"},
           {"scale", {{"domain", {0, 1}}}}}},
         {"y",
          {{"field", "value"},
           {"type", "quantitative"},
           {"title", nullptr},
           {"scale", {{"domain", {0, 1}}}}}},
         {"color", {{"field", "measure"}, {"type", "nominal"}, {"title", nullptr}}},
         {"tooltip", {{{"field", "measure"}}, {{"field", "level"}}, {{"field", "value"}}}}}}});
  layers.push_back({{"mark", {{"type", "rule"}, {"color", "#888"}, {"strokeDash", {4, 3}}}},
                    {"encoding", {{"y", {{"datum", kTargetAlphaLambdaPass}}}}}});
  Figure f;
  f.slug = "lambda";
  f.title = "Alpha-lambda pass fraction and relative accuracy against lambda";
  f.caption = fmt::format(
      "Over {} evaluated trajectories: the share passing alpha-lambda (alpha = {}, beta = {}) "
      "and the median relative accuracy on RUL, at each lambda; dashed: the 90 % pass target.",
      Num(NumberAt(j, "evaluated_runs"), 8), Num(NumberAt(j, "alpha"), 3),
      Num(NumberAt(j, "beta"), 3));
  f.spec =
      TopLevel({{"width", 600}, {"height", 240}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Figure CoverageFigure(const nlohmann::json& j) {
  const nlohmann::json rows = LevelRows(Child(j, "interval_coverage"), "empirical coverage");
  const nlohmann::json axis = {{"type", "quantitative"}, {"scale", {{"domain", {0, 1}}}}};
  nlohmann::json x = axis, y = axis;
  x["field"] = "level";
  x["title"] = "nominal interval probability";
  y["field"] = "value";
  y["title"] = "empirical coverage";
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"data", {{"values", {{{"a", 0}, {"b", 0}}, {{"a", 1}, {"b", 1}}}}}},
                    {"mark", {{"type", "line"}, {"color", "#888"}, {"strokeDash", {4, 3}}}},
                    {"encoding",
                     {{"x", {{"field", "a"}, {"type", "quantitative"}}},
                      {"y", {{"field", "b"}, {"type", "quantitative"}}}}}});
  layers.push_back(
      {{"data", {{"values", rows}}},
       {"mark", {{"type", "point"}, {"filled", true}, {"size", 90}}},
       {"encoding",
        {{"x", x}, {"y", y}, {"tooltip", {{{"field", "level"}}, {{"field", "value"}}}}}}});
  Figure f;
  f.slug = "coverage";
  f.title = "Calibration of the RUL intervals";
  f.caption =
      "Share of predictions whose interval holds the true RUL, against the interval's "
      "nominal probability; a calibrated prognoser lies on the dashed diagonal.";
  f.spec = TopLevel({{"width", 300}, {"height", 300}, {"layer", layers}});
  return f;
}

Section BuildEvaluation(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  CheckVersion(in, kEvaluationSchema);
  const auto& j = in.json;
  Section s;
  s.title = "Prognostics evaluation: " + in.path;
  s.files = {in.path};
  s.key.push_back({"mechanism", StringAt(j, "mechanism")});
  s.key.push_back(
      {"trajectories", fmt::format("{} evaluated of {} ({})", Num(NumberAt(j, "evaluated_runs"), 8),
                                   Num(NumberAt(j, "runs"), 8), StringAt(j, "source"))});
  const double pass = NumberAt(Child(j, "alpha_lambda_pass_fraction"), "0.5");
  s.key.push_back({"alpha-lambda pass fraction at lambda 0.5", Percent(pass),
                   pass >= kTargetAlphaLambdaPass ? Status::kOk : Status::kFail, ">= 90 %"});
  const double ra = NumberAt(Child(j, "relative_accuracy_median"), "0.5");
  s.key.push_back({"median relative accuracy at lambda 0.5", Num(ra, 3),
                   ra >= kTargetRelativeAccuracy ? Status::kOk : Status::kFail, ">= 0.8"});
  const double cov = NumberAt(Child(j, "interval_coverage"), "0.9");
  s.key.push_back(
      {"coverage of the 90 % interval", Percent(cov),
       cov >= kTargetCoverageLow && cov <= kTargetCoverageHigh ? Status::kOk : Status::kFail,
       "85-95 %"});
  const double ph = NumberAt(j, "prognostic_horizon_fraction_median");
  s.key.push_back({"median prognostic horizon", Percent(ph, 0) + " of life",
                   ph >= kTargetHorizonFraction ? Status::kOk : Status::kFail, ">= 50 %"});
  s.figures.push_back(LambdaFigure(j));
  s.figures.push_back(CoverageFigure(j));
  return s;
}

}  // namespace prognostics_section

const SectionType kPrognosticsSection = {"prognostics", "prognostics run summary JSON",
                                         prognostics_section::RecogniseRun,
                                         prognostics_section::BuildRun};
const SectionType kPrognosticsEvaluationSection = {
    "prognostics-evaluation", "prognostics evaluation JSON",
    prognostics_section::RecogniseEvaluation, prognostics_section::BuildEvaluation};

}  // namespace emaphm::report
