// Diagnosis evaluation section: `emaphm diagnose evaluate -o eval.json` (docs/diagnosis.md §7;
// recognised by its confusion_matrix, false_alarms and detection_delay members).
//
// Figures: the confusion matrix (truth class x isolated class); false alarms per hour per mode
// with the exact 95 % Poisson upper bound; the detection delay of every run per mode.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "section.h"
#include "emaphm/core/statistics.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace evaluation_section {

constexpr const char* kTruth[] = {"healthy", "winding_short", "bearing_wear", "position_sensor"};
// Every class `diagnose evaluate` can isolate, in its order (diagnosis_json.cc); a column is
// drawn when the evaluation has it (older evaluations lack the later modes).
constexpr const char* kPredicted[] = {"healthy",         "winding_short",   "bearing_wear",
                                      "position_sensor", "unknown",         "demagnetization",
                                      "backlash",        "jam",             "multiple"};
constexpr const char* kModes[] = {"winding_short", "bearing_wear", "position_sensor"};

Role Recognise(const Input& in) {
  const auto& j = in.json;
  return !in.is_series && j.is_object() && j.contains("confusion_matrix") &&
                 j.contains("false_alarms") && j.contains("detection_delay")
             ? Role::kPrimary
             : Role::kNone;
}

Figure ConfusionFigure(const nlohmann::json& cm) {
  std::vector<std::string> predicted;
  for (const char* p : kPredicted) {
    bool present = false;
    for (const char* t : kTruth) {
      const nlohmann::json& row = Child(cm, t);
      present = present || (row.is_object() && row.contains(p));
    }
    if (present) predicted.emplace_back(p);
  }
  nlohmann::json rows = nlohmann::json::array();
  for (const char* t : kTruth) {
    double total = 0.0;
    for (const std::string& p : predicted) {
      total += std::max(0.0, NumberAt(Child(cm, t), p.c_str()));
    }
    for (const std::string& p : predicted) {
      const double n = NumberAt(Child(cm, t), p.c_str());
      rows.push_back({{"truth", t},
                      {"predicted", p},
                      {"count", Number(n)},
                      {"fraction", Number(total > 0 ? n / total : 0.0)}});
    }
  }
  const nlohmann::json x = {{"field", "predicted"},
                            {"type", "nominal"},
                            {"sort", predicted},
                            {"title", "isolated class"},
                            {"axis", {{"orient", "top"}, {"labelAngle", 0}}}};
  const nlohmann::json y = {
      {"field", "truth"}, {"type", "nominal"}, {"sort", kTruth}, {"title", "truth class"}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"mark", {{"type", "rect"}, {"stroke", "white"}}},
       {"encoding",
        {{"x", x},
         {"y", y},
         {"color",
          {{"field", "fraction"},
           {"type", "quantitative"},
           {"title", "share of the row"},
           {"scale", {{"domain", {0, 1}}, {"scheme", "blues"}}}}},
         {"tooltip", {{{"field", "truth"}}, {{"field", "predicted"}}, {{"field", "count"}}}}}}});
  layers.push_back(CellLabelLayer(x, y, "count", "fraction", 0.5, 12));
  Figure f;
  f.slug = "confusion";
  f.title = "Confusion matrix";
  f.caption =
      "Steady windows with no fault or exactly one, by truth class (rows) and the class the "
      "diagnosis isolated (columns); colour: share of the row.";
  f.spec =
      TopLevel({{"width", 600}, {"height", 220}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

struct Rate {
  std::string mode;
  int count = 0;
  double hours = 0.0;
};

std::vector<Rate> FalseAlarmRates(const nlohmann::json& fa) {
  std::vector<Rate> out;
  for (const char* m : kModes) {
    const auto& e = Child(fa, m);
    if (e.is_object())
      out.push_back({m, static_cast<int>(NumberAt(e, "count")), NumberAt(e, "fault_free_hours")});
  }
  const auto& any = Child(fa, "any_mode_in_healthy_time");
  if (any.is_object()) {
    out.push_back({"any mode (healthy time)", static_cast<int>(NumberAt(any, "count")),
                   NumberAt(any, "healthy_hours")});
  }
  return out;
}

Figure FalseAlarmFigure(const std::vector<Rate>& rates) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : rates) {
    if (!(r.hours > 0)) continue;
    rows.push_back({{"mode", r.mode},
                    {"count", r.count},
                    {"hours", Number(r.hours)},
                    {"rate", Number(r.count / r.hours)},
                    {"upper", Number(PoissonUpperBound(std::max(r.count, 0), 0.95) / r.hours)}});
  }
  const nlohmann::json y = {
      {"field", "mode"}, {"type", "nominal"}, {"title", nullptr}, {"sort", nullptr}};
  const nlohmann::json tip = {{{"field", "mode"}},
                              {{"field", "count"}},
                              {{"field", "hours"}, {"title", "hours observed"}},
                              {{"field", "rate"}, {"title", "per hour"}},
                              {{"field", "upper"}, {"title", "95 % upper bound per hour"}}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rule"}, {"strokeWidth", 2}, {"color", "#888"}}},
                    {"encoding",
                     {{"y", y},
                      {"x",
                       {{"field", "rate"},
                        {"type", "quantitative"},
                        {"title", "false alarms per hour (bar: 95 % upper bound)"}}},
                      {"x2", {{"field", "upper"}}},
                      {"tooltip", tip}}}});
  layers.push_back(
      {{"mark", {{"type", "tick"}, {"thickness", 2}, {"color", "#888"}}},
       {"encoding",
        {{"y", y}, {"x", {{"field", "upper"}, {"type", "quantitative"}}}, {"tooltip", tip}}}});
  layers.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 80}, {"color", "#d62728"}}},
       {"encoding",
        {{"y", y}, {"x", {{"field", "rate"}, {"type", "quantitative"}}}, {"tooltip", tip}}}});
  Figure f;
  f.slug = "false-alarms";
  f.title = "False alarms per hour with the 95 % upper bound";
  f.caption =
      "Point: observed false alarms per hour of each mode's fault-free time; the bar extends "
      "to the exact one-sided 95 % Poisson upper bound (k = 0 gives 3.0 / hours).";
  f.spec = TopLevel({{"width", 600}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Figure DelayFigure(const nlohmann::json& j) {
  nlohmann::json rows = nlohmann::json::array();
  int run = 0;
  for (const auto& r : Child(j, "runs_detail")) {
    ++run;
    const std::string name =
        StringAt(r, "file").empty() ? fmt::format("run {}", run) : StringAt(r, "file");
    for (const char* m : kModes) {
      const auto& all = Child(Child(Child(r, "detection_delay"), m), "all");
      const double mean = NumberAt(all, "mean_s"), mx = NumberAt(all, "max_s");
      if (std::isfinite(mean)) {
        rows.push_back({{"mode", m}, {"run", name}, {"mean", Number(mean)}, {"max", Number(mx)}});
      }
    }
  }
  const nlohmann::json y = {
      {"field", "mode"}, {"type", "nominal"}, {"title", nullptr}, {"sort", kModes}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rule"}, {"color", "#9ecae1"}}},
                    {"encoding",
                     {{"y", y},
                      {"x", {{"field", "mean"}, {"type", "quantitative"}}},
                      {"x2", {{"field", "max"}}}}}});
  layers.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}, {"opacity", 0.7}}},
       {"encoding",
        {{"y", y},
         {"x",
          {{"field", "mean"},
           {"type", "quantitative"},
           {"title", "detection delay per run [s] (point: mean, line: to the max)"}}},
         {"tooltip",
          {{{"field", "run"}}, {{"field", "mode"}}, {{"field", "mean"}}, {{"field", "max"}}}}}}});
  Figure f;
  f.slug = "delays";
  f.title = "Detection delay distribution";
  f.caption = fmt::format(
      "Delay from the truth crossing the detect level to the first confirmed "
      "window, per run ({} run(s)) and mode.",
      run);
  f.spec =
      TopLevel({{"width", 600}, {"height", 120}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  const auto& j = in.json;
  Section s;
  s.title = "Diagnosis evaluation: " + in.path;
  s.files = {in.path};
  s.key.push_back({"runs", Num(NumberAt(j, "runs"), 8)});
  s.key.push_back({"simulated hours", Num(NumberAt(j, "simulated_hours"), 4)});
  s.key.push_back({"isolation accuracy (detected windows)",
                   Percent(NumberAt(Child(j, "isolation"), "accuracy_of_detected"))});
  for (const char* m : kModes) {
    const auto& d = Child(Child(j, "detection_delay"), m);
    const double onsets = NumberAt(d, "onsets"), missed = NumberAt(d, "missed");
    if (onsets > 0) {
      s.key.push_back({fmt::format("{}: missed detections", m),
                       fmt::format("{} of {}", Num(missed, 8), Num(onsets, 8)),
                       missed > 0 ? Status::kFail : Status::kOk, "0"});
    }
  }
  const auto rates = FalseAlarmRates(Child(j, "false_alarms"));
  for (const auto& r : rates) {
    if (r.hours > 0) {
      s.key.push_back({fmt::format("false alarms, {}", r.mode),
                       fmt::format("{} in {} h ({} /h, 95 % upper bound {} /h)", r.count,
                                   Num(r.hours, 3), Num(r.count / r.hours, 3),
                                   Num(PoissonUpperBound(r.count, 0.95) / r.hours, 3))});
    }
  }
  s.figures.push_back(ConfusionFigure(Child(j, "confusion_matrix")));
  s.figures.push_back(FalseAlarmFigure(rates));
  if (!Child(j, "runs_detail").empty()) {
    s.figures.push_back(DelayFigure(j));
  } else {
    s.notes.push_back("no per-run detail (runs_detail): the delay distribution is not plotted");
  }
  return s;
}

}  // namespace evaluation_section

const SectionType kEvaluationSection = {"evaluation", "diagnosis evaluation JSON",
                                        evaluation_section::Recognise, evaluation_section::Build};

}  // namespace emaphm::report
