// Fault-insertion campaign section: `emaphm campaign summary RESULTS --json FILE`
// (docs/campaigns.md §4; recognised by "kind": "emaphm.campaign_summary").
//
// Figures: detection probability against inserted severity per failure mode, with the 95 %
// Wilson interval; the confusion matrix (inserted mode x isolated output). Table: per mode the
// detection and isolation probabilities, time to detect and severity error.
#include <fmt/format.h>

#include <cmath>

#include "section.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace campaign_section {

Role Recognise(const Input& in) {
  return !in.is_series && in.json.is_object() &&
                 StringAt(in.json, "kind") == "emaphm.campaign_summary"
             ? Role::kPrimary
             : Role::kNone;
}

Figure DetectionFigure(const nlohmann::json& modes) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [id, m] : modes.items()) {
    for (const auto& l : Child(m, "levels")) {
      const auto& iv = Child(l, "detection_interval");
      if (!std::isfinite(NumberAt(l, "detection_probability")) || iv.size() != 2) continue;
      rows.push_back({{"mode", id},
                      {"severity", Number(NumberAt(l, "severity"))},
                      {"pd", Number(NumberAt(l, "detection_probability"))},
                      {"lo", iv[0]},
                      {"hi", iv[1]},
                      {"runs", Number(NumberAt(l, "runs_scored"))}});
    }
  }
  const nlohmann::json x = {{"field", "severity"},
                            {"type", "quantitative"},
                            {"title", "inserted severity (units of the simulator target)"}};
  const nlohmann::json tip = {{{"field", "mode"}}, {{"field", "severity"}}, {{"field", "pd"}},
                              {{"field", "lo"}},   {{"field", "hi"}},       {{"field", "runs"}}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rule"}, {"color", "#9ecae1"}, {"strokeWidth", 2}}},
                    {"encoding",
                     {{"x", x},
                      {"y", {{"field", "lo"}, {"type", "quantitative"}}},
                      {"y2", {{"field", "hi"}}},
                      {"tooltip", tip}}}});
  layers.push_back(
      {{"mark", {{"type", "point"}, {"filled", true}, {"size", 60}, {"color", "#d62728"}}},
       {"encoding",
        {{"x", x},
         {"y",
          {{"field", "pd"},
           {"type", "quantitative"},
           {"title", "detection probability"},
           {"scale", {{"domain", {0, 1}}}}}},
         {"tooltip", tip}}}});
  Figure f;
  f.slug = "campaign-detection";
  f.title = "Detection probability against severity";
  f.caption =
      "Per failure mode and inserted severity level: the share of runs detected (point) and its "
      "95 % Wilson interval (bar). Each panel has its own severity axis.";
  f.spec = TopLevel({{"data", {{"values", rows}}},
                     {"facet", {{"field", "mode"}, {"type", "nominal"}, {"title", nullptr}}},
                     {"columns", 3},
                     {"resolve", {{"scale", {{"x", "independent"}}}}},
                     {"spec", {{"width", 180}, {"height", 120}, {"layer", layers}}}});
  return f;
}

Figure ConfusionFigure(const nlohmann::json& c) {
  nlohmann::json rows = nlohmann::json::array();
  const auto& names = Child(c, "rows");
  const auto& cols = Child(c, "columns");
  const auto& counts = Child(c, "counts");
  for (std::size_t i = 0; i < names.size() && i < counts.size(); ++i) {
    double total = 0.0;
    for (const auto& n : counts[i]) total += n.get<double>();
    for (std::size_t k = 0; k < cols.size() && k < counts[i].size(); ++k) {
      const double n = counts[i][k].get<double>();
      rows.push_back({{"inserted", names[i]},
                      {"isolated", cols[k]},
                      {"count", Number(n)},
                      {"fraction", Number(total > 0 ? n / total : 0.0)}});
    }
  }
  const nlohmann::json x = {{"field", "isolated"},
                            {"type", "nominal"},
                            {"sort", cols},
                            {"title", "isolated output"},
                            {"axis", {{"orient", "top"}}}};
  const nlohmann::json y = {
      {"field", "inserted"}, {"type", "nominal"}, {"sort", names}, {"title", "inserted"}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rect"}, {"stroke", "white"}}},
                    {"encoding",
                     {{"x", x},
                      {"y", y},
                      {"color",
                       {{"field", "fraction"},
                        {"type", "quantitative"},
                        {"title", "share of the row"},
                        {"scale", {{"domain", {0, 1}}, {"scheme", "blues"}}}}}}}});
  layers.push_back({{"mark", {{"type", "text"}}},
                    {"encoding", {{"x", x}, {"y", y}, {"text", {{"field", "count"}}}}}});
  Figure f;
  f.slug = "campaign-confusion";
  f.title = "Confusion matrix over failure modes";
  f.caption =
      "Runs by inserted failure mode (rows) and the output the diagnosis isolated "
      "(columns, 'none' = no alarm after onset); colour: share of the row.";
  f.spec = TopLevel({{"width", 400}, {"data", {{"values", rows}}}, {"layer", layers}});
  return f;
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  const auto& j = in.json;
  Section s;
  s.title = "Fault-insertion campaign: " + StringAt(j, "campaign");
  s.files = {in.path};
  const auto& runs = Child(j, "runs");
  s.key.push_back({"runs stored", fmt::format("{} of {}", Num(NumberAt(runs, "stored"), 8),
                                              Num(NumberAt(runs, "planned"), 8))});
  const auto& h = Child(j, "healthy");
  s.key.push_back({"false alarms (healthy runs)",
                   fmt::format("{} in {} h ({} /h, 95 % upper bound {} /h)",
                               Num(NumberAt(h, "false_alarms"), 8), Num(NumberAt(h, "hours"), 3),
                               Num(NumberAt(h, "false_alarm_rate_per_h"), 3),
                               Num(NumberAt(h, "false_alarm_rate_upper_95_per_h"), 3))});
  Table t;
  t.caption =
      "Per failure mode (DXC terms): detection probability with its 95 % interval, "
      "correct isolation, time to detect, severity error.";
  t.header = {"failure mode", "runs",           "Pd",          "95 % interval",
              "P isolation",  "TTD median [s]", "TTD p90 [s]", "severity RMSE"};
  for (const auto& [id, m] : Child(j, "failure_modes").items()) {
    const auto& iv = Child(m, "detection_interval");
    t.rows.push_back(
        {id, Num(NumberAt(m, "runs_scored"), 8), Percent(NumberAt(m, "detection_probability")),
         iv.size() == 2 && iv[0].is_number() && iv[1].is_number()
             ? fmt::format("[{}, {}]", Percent(iv[0].get<double>()), Percent(iv[1].get<double>()))
             : "-",
         Percent(NumberAt(m, "isolation_probability")), Num(NumberAt(m, "median_delay_s"), 3),
         Num(NumberAt(m, "p90_delay_s"), 3), Num(NumberAt(m, "severity_rmse"), 3)});
  }
  s.tables.push_back(std::move(t));
  s.figures.push_back(DetectionFigure(Child(j, "failure_modes")));
  s.figures.push_back(ConfusionFigure(Child(j, "confusion")));
  return s;
}

}  // namespace campaign_section

const SectionType kCampaignSection = {"campaign", "campaign summary JSON",
                                      campaign_section::Recognise, campaign_section::Build};

}  // namespace emaphm::report
