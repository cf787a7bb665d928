// Design section: `emaphm design analyze -f json` (schema emaphm.design.analysis/1,
// docs/design-model.md §4).
//
// Figures: the criticality matrix as a heat map (severity x occurrence level, coloured by risk
// region, the modes listed in each cell); reliability of the system, the sensors and the least
// reliable fault paths; ambiguity groups; prognostic coverage by area and condition; the trade
// study's Pareto front.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"
#include "section.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace design_section {

constexpr const char* kSchema = "emaphm.design.analysis/";
constexpr const char* kRoman[] = {"I", "II", "III", "IV"};
constexpr std::size_t kCellModes = 4;  // mode ids written in a heat-map cell
constexpr std::size_t kPaths = 6;      // least reliable paths plotted

Role Recognise(const Input& in) {
  return !in.is_series && StringAt(in.json, "schema").rfind(kSchema, 0) == 0 ? Role::kPrimary
                                                                             : Role::kNone;
}

std::string SeverityLabel(int severity) {
  return severity >= 1 && severity <= 4 ? fmt::format("{} ({})", kRoman[severity - 1], severity)
                                        : fmt::format("{}", severity);
}

Figure CriticalityFigure(const nlohmann::json& c) {
  nlohmann::json cells = nlohmann::json::array();
  std::vector<std::string> levels, severities;
  for (const auto& l : Child(c, "levels")) levels.push_back(StringAt(l, "name"));
  for (int sev = 1; sev <= 4; ++sev) severities.push_back(SeverityLabel(sev));
  for (const auto& cell : Child(c, "matrix")) {
    const auto& modes = Child(cell, "modes");
    std::vector<std::string> lines = {fmt::format("{} mode(s)", modes.size())};
    std::string all;
    for (const auto& m : modes) {
      if (!m.is_string()) continue;
      all += (all.empty() ? "" : ", ") + m.get<std::string>();
      if (lines.size() <= kCellModes) lines.push_back(m.get<std::string>());
    }
    if (modes.size() > kCellModes)
      lines.push_back(fmt::format("... ({} more)", modes.size() - kCellModes));
    if (modes.empty()) lines = {""};
    cells.push_back({{"severity", SeverityLabel(static_cast<int>(NumberAt(cell, "severity")))},
                     {"level", StringAt(cell, "level")},
                     {"region", StringAt(cell, "region")},
                     {"count", modes.size()},
                     {"lines", lines},
                     {"modes", all}});
  }
  const nlohmann::json enc_x = {{"field", "level"},
                                {"type", "ordinal"},
                                {"sort", levels},
                                {"title", "occurrence level"},
                                {"axis", {{"labelAngle", 0}, {"orient", "top"}}}};
  const nlohmann::json enc_y = {{"field", "severity"},
                                {"type", "ordinal"},
                                {"sort", severities},
                                {"title", "severity category"}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"mark", {{"type", "rect"}, {"stroke", "white"}, {"strokeWidth", 2}}},
       {"encoding",
        {{"x", enc_x},
         {"y", enc_y},
         {"color",
          {{"field", "region"},
           {"type", "nominal"},
           {"title", "risk region"},
           {"scale", RegionScale({"high", "medium", "low"})}}},
         {"opacity",
          {{"condition", {{"test", "datum.count > 0"}, {"value", 0.85}}}, {"value", 0.3}}},
         {"tooltip",
          {{{"field", "severity"}},
           {{"field", "level"}},
           {{"field", "region"}},
           {{"field", "modes"}}}}}}});
  layers.push_back(
      {{"mark", {{"type", "text"}, {"fontSize", 10}, {"lineHeight", 12}, {"color", "#111"}}},
       {"encoding", {{"x", enc_x}, {"y", enc_y}, {"text", {{"field", "lines"}}}}}});
  Figure f;
  f.slug = "criticality-matrix";
  f.title = "Criticality matrix";
  f.caption = fmt::format(
      "Failure modes by severity category (MIL-STD-1629A) and occurrence "
      "level ({} method), coloured by the risk region of the cell; each cell "
      "lists up to {} modes (all of them in the tooltip).",
      StringAt(c, "method"), kCellModes);
  f.spec = TopLevel(
      {{"width", kWidth}, {"height", 4 * 110}, {"data", {{"values", cells}}}, {"layer", layers}});
  return f;
}

Figure ReliabilityFigure(const nlohmann::json& r) {
  std::vector<double> t;
  for (const auto& x : Child(r, "times_h")) t.push_back(x.get<double>());
  auto values = [](const nlohmann::json& a) {
    std::vector<double> v;
    for (const auto& x : a) v.push_back(x.is_number() ? x.get<double>() : NAN);
    return v;
  };
  std::vector<Series> series = {{"system", t, values(Child(r, "system"))}};
  if (!Child(r, "sensors").empty()) series.push_back({"sensors", t, values(Child(r, "sensors"))});
  std::vector<std::pair<double, const nlohmann::json*>> paths;
  for (const auto& p : Child(r, "paths")) {
    const auto& rel = Child(p, "reliability");
    if (!rel.empty() && rel.back().is_number()) paths.emplace_back(rel.back().get<double>(), &p);
  }
  std::stable_sort(paths.begin(), paths.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < std::min(kPaths, paths.size()); ++i) {
    std::string name;
    for (const auto& m : Child(*paths[i].second, "modes"))
      name += (name.empty() ? "" : " > ") + m.get<std::string>();
    series.push_back({"path " + name, t, values(Child(*paths[i].second, "reliability"))});
  }
  for (auto& s : series) s.y.resize(t.size(), NAN);
  nlohmann::json spec = {
      {"width", kWidth},
      {"height", 260},
      {"data", SeriesData(series)},
      {"transform", FlattenXY()},
      {"mark", {{"type", "line"}, {"point", true}}},
      {"encoding",
       {{"x", {{"field", "x"}, {"type", "quantitative"}, {"title", "operating time [h]"}}},
        {"y",
         {{"field", "y"},
          {"type", "quantitative"},
          {"title", "reliability R(t)"},
          {"scale", {{"domain", {0, 1}}}}}},
        {"color",
         {{"field", "series"},
          {"type", "nominal"},
          {"title", nullptr},
          {"sort", nullptr},
          {"legend", {{"orient", "bottom"}, {"columns", 1}, {"labelLimit", 900}}}}},
        {"tooltip",
         {{{"field", "series"}},
          {{"field", "x"}, {"title", "t [h]"}},
          {{"field", "y"}, {"title", "R"}}}}}}};
  Figure f;
  f.slug = "reliability";
  f.title = "Reliability: system, sensors and the least reliable fault paths";
  f.caption = fmt::format(
      "R(t) of the whole system, of the sensor set, and of the {} fault paths "
      "with the lowest reliability at the horizon (of {} paths{}).",
      std::min(kPaths, paths.size()), Num(NumberAt(r, "total_paths"), 8),
      Child(r, "paths_truncated").is_boolean() && Child(r, "paths_truncated").get<bool>()
          ? ", list truncated"
          : "");
  f.spec = TopLevel(spec);
  return f;
}

Figure AmbiguityFigure(const nlohmann::json& d, Section* s) {
  nlohmann::json rows = nlohmann::json::array();
  int singles = 0;
  for (const auto& g : Child(d, "groups")) {
    const auto& modes = Child(g, "modes");
    if (modes.size() <= 1) {
      ++singles;
      continue;
    }
    std::string names;
    for (const auto& m : modes) names += (names.empty() ? "" : ", ") + m.get<std::string>();
    std::string tests;
    for (const auto& t : Child(g, "tests"))
      tests += (tests.empty() ? "" : ", ") + t.get<std::string>();
    rows.push_back({{"group", names},
                    {"size", modes.size()},
                    {"weight", Number(NumberAt(g, "weight"))},
                    {"lrus", Number(NumberAt(g, "lrus"))},
                    {"tests", tests.empty() ? "(undetected)" : tests}});
  }
  if (rows.empty()) s->notes.push_back("no ambiguity group of more than one mode");
  nlohmann::json spec = {
      {"width", 360},
      {"data", {{"values", rows}}},
      {"mark", "bar"},
      {"encoding",
       {{"y",
         {{"field", "group"},
          {"type", "nominal"},
          {"sort", "-x"},
          {"title", nullptr},
          {"axis", {{"labelLimit", 380}}}}},
        {"x",
         {{"field", "weight"},
          {"type", "quantitative"},
          {"title", "rate-weighted share of the modes"}}},
        {"color", {{"field", "lrus"}, {"type", "ordinal"}, {"title", "LRUs in group"}}},
        {"tooltip",
         {{{"field", "group"}},
          {{"field", "tests"}, {"title", "test signature"}},
          {{"field", "weight"}},
          {{"field", "lrus"}}}}}}};
  Figure f;
  f.slug = "ambiguity-groups";
  f.title = "Ambiguity groups";
  f.caption = fmt::format(
      "Groups of failure modes with the same test signature (not separable by "
      "the tests used), by their rate-weighted share; {} mode(s) are isolated "
      "alone.",
      singles);
  f.spec = TopLevel(spec);
  return f;
}

Figure CoverageFigure(const nlohmann::json& cv) {
  nlohmann::json rows = nlohmann::json::array();
  const std::pair<const char*, const char*> areas[] = {
      {"sc", "safety critical"}, {"fc", "flight critical"}, {"-", "other"}};
  for (const auto& [key, label] : areas) {
    for (const char* cond : {"ok", "warning", "alarm"}) {
      const double n = NumberAt(Child(Child(cv, "counts"), key), cond);
      if (std::isfinite(n)) rows.push_back({{"area", label}, {"condition", cond}, {"modes", n}});
    }
  }
  nlohmann::json spec = {
      {"width", kWidth - 200},
      {"data", {{"values", rows}}},
      {"mark", "bar"},
      {"encoding",
       {{"y",
         {{"field", "area"},
          {"type", "nominal"},
          {"title", nullptr},
          {"sort", {"safety critical", "flight critical", "other"}}}},
        {"x", {{"field", "modes"}, {"type", "quantitative"}, {"title", "failure modes"}}},
        {"color",
         {{"field", "condition"},
          {"type", "nominal"},
          {"scale", RegionScale({"ok", "warning", "alarm"})}}},
        {"order", {{"field", "condition"}, {"sort", "descending"}}},
        {"tooltip", {{{"field", "area"}}, {{"field", "condition"}}, {{"field", "modes"}}}}}}};
  Figure f;
  f.slug = "coverage";
  f.title = "Prognostic coverage by area and condition";
  f.caption = fmt::format(
      "Failure modes per criticality area and coverage condition (ok, warning, "
      "alarm against the area's thresholds); rate-weighted mean coverage {}.",
      Percent(NumberAt(cv, "mean_weighted")));
  f.spec = TopLevel(spec);
  return f;
}

nlohmann::json TradeRow(const nlohmann::json& p, const char* set) {
  std::string sel;
  for (const auto& x : Child(p, "selected"))
    sel += (sel.empty() ? "" : ", ") + x.get<std::string>();
  return {{"set", set},
          {"cost", Number(NumberAt(p, "cost"))},
          {"objective", Number(NumberAt(p, "objective"))},
          {"detection", Number(NumberAt(p, "detection"))},
          {"isolation", Number(NumberAt(p, "isolation"))},
          {"coverage", Number(NumberAt(p, "coverage"))},
          {"selected", sel.empty() ? "(baseline only)" : sel}};
}

Figure TradeFigure(const nlohmann::json& t) {
  nlohmann::json front = nlohmann::json::array(), points = nlohmann::json::array();
  for (const auto& p : Child(t, "pareto")) front.push_back(TradeRow(p, "Pareto front"));
  for (const auto& p : Child(t, "greedy_path")) points.push_back(TradeRow(p, "greedy path"));
  for (const char* k : {"none", "best", "all"}) {
    if (Child(t, k).is_object()) points.push_back(TradeRow(Child(t, k), k));
  }
  const nlohmann::json x = {
      {"field", "cost"}, {"type", "quantitative"}, {"title", "cost of the added tests"}};
  const nlohmann::json y = {{"field", "objective"},
                            {"type", "quantitative"},
                            {"title", "objective (weighted detection, isolation, coverage)"},
                            {"scale", {{"zero", false}}}};
  const nlohmann::json tip = {{{"field", "set"}},       {{"field", "cost"}},
                              {{"field", "objective"}}, {{"field", "detection"}},
                              {{"field", "isolation"}}, {{"field", "coverage"}},
                              {{"field", "selected"}}};
  const nlohmann::json colour = {
      {"field", "set"},
      {"type", "nominal"},
      {"title", nullptr},
      {"scale",
       {{"domain", {"Pareto front", "greedy path", "none", "best", "all"}},
        {"range", {"#1f77b4", "#9467bd", "#7f7f7f", "#d62728", "#2ca02c"}}}}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"data", {{"values", front}}},
                    {"mark", {{"type", "line"}, {"point", true}, {"interpolate", "step-after"}}},
                    {"encoding", {{"x", x}, {"y", y}, {"color", colour}, {"tooltip", tip}}}});
  layers.push_back({{"data", {{"values", points}}},
                    {"mark", {{"type", "point"}, {"filled", true}, {"size", 90}}},
                    {"encoding",
                     {{"x", x},
                      {"y", y},
                      {"color", colour},
                      {"shape", {{"field", "set"}, {"type", "nominal"}, {"legend", nullptr}}},
                      {"tooltip", tip}}}});
  Figure f;
  f.slug = "trade-pareto";
  f.title = "Trade study: Pareto front";
  f.caption = fmt::format(
      "Objective against cost of every non-dominated test set ({} method, {} "
      "evaluations); 'best' is the chosen set within the budget.",
      StringAt(t, "method"), Num(NumberAt(t, "evaluations"), 8));
  f.spec = TopLevel({{"width", kWidth - 160}, {"height", 280}, {"layer", layers}});
  return f;
}

void Keys(const nlohmann::json& j, Section* s) {
  const auto& counts = Child(Child(j, "model"), "counts");
  s->key.push_back({"failure modes", Num(NumberAt(counts, "failure_modes"), 8)});
  const auto& c = Child(j, "criticality");
  if (c.is_object()) {
    s->key.push_back({"high-risk modes", fmt::format("{}", Child(c, "high_risk").size())});
  }
  const auto& d = Child(j, "diagnosability");
  if (d.is_object()) {
    s->key.push_back({"detection (rate-weighted)", Percent(NumberAt(d, "detection_weighted"))});
    s->key.push_back({"isolation to one mode (rate-weighted)",
                      Percent(NumberAt(Child(Child(d, "isolation"), "mode_weighted"), "le1"))});
    s->key.push_back({"isolation to one LRU (rate-weighted)",
                      Percent(NumberAt(Child(Child(d, "isolation"), "lru_weighted"), "le1"))});
    const std::size_t undetected = Child(d, "undetected").size();
    s->key.push_back({"undetected modes", fmt::format("{}", undetected),
                      undetected ? Status::kFail : Status::kOk, "0"});
  }
  const auto& cv = Child(j, "coverage");
  if (cv.is_object()) {
    s->key.push_back(
        {"prognostic coverage (rate-weighted mean)", Percent(NumberAt(cv, "mean_weighted"))});
    for (const auto& [area, label] :
         {std::pair{"sc", "safety-critical"}, std::pair{"fc", "flight-critical"}}) {
      const double alarms = NumberAt(Child(Child(cv, "counts"), area), "alarm");
      if (std::isfinite(alarms)) {
        s->key.push_back({fmt::format("{} modes with coverage in alarm", label), Num(alarms, 8),
                          alarms > 0 ? Status::kFail : Status::kOk, "0"});
      }
    }
  }
  const auto& best = Child(Child(j, "trade"), "best");
  if (best.is_object()) {
    s->key.push_back({"trade study: best set",
                      fmt::format("objective {} at cost {}", Num(NumberAt(best, "objective"), 3),
                                  Num(NumberAt(best, "cost"), 6))});
  }
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  const auto& j = in.json;
  Section s;
  const std::string schema = StringAt(j, "schema");
  if (schema != std::string(kSchema) + "1") {
    throw InputError(SourceMark{in.path, 0, 0}, "schema",
                     fmt::format("'{}' is not supported (this report reads {}1)", schema, kSchema));
  }
  s.title = "Design: " + StringAt(Child(j, "model"), "name");
  s.files = {in.path};
  Keys(j, &s);
  if (Child(j, "criticality").is_object())
    s.figures.push_back(CriticalityFigure(Child(j, "criticality")));
  if (Child(j, "reliability").is_object())
    s.figures.push_back(ReliabilityFigure(Child(j, "reliability")));
  if (Child(j, "diagnosability").is_object())
    s.figures.push_back(AmbiguityFigure(Child(j, "diagnosability"), &s));
  if (Child(j, "coverage").is_object()) s.figures.push_back(CoverageFigure(Child(j, "coverage")));
  if (Child(j, "trade").is_object()) s.figures.push_back(TradeFigure(Child(j, "trade")));
  for (const char* a : {"criticality", "reliability", "diagnosability", "coverage", "trade"}) {
    if (!Child(j, a).is_object())
      s.notes.push_back(fmt::format("the file has no '{}' analysis", a));
  }
  return s;
}

}  // namespace design_section

const SectionType kDesignSection = {"design", "design analysis JSON (emaphm.design.analysis/1)",
                                    design_section::Recognise, design_section::Build};

}  // namespace emaphm::report
