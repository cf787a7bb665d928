// Rig validation section: `emaphm validate cranfield --json` (schema emaphm.validation.rig/1,
// docs/validation-cranfield.md).
//
// Figures: detection rate per fault stage per detector (heat map); false-alarm rate per detector
// against the target; isolation confusion matrix per detector.
#include <fmt/format.h>

#include <cmath>

#include "emaphm/core/error.h"
#include "section.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace rig_section {

constexpr const char* kSchema = "emaphm.validation.rig/";

Role Recognise(const Input& in) {
  return !in.is_series && StringAt(in.json, "schema").rfind(kSchema, 0) == 0 ? Role::kPrimary
                                                                             : Role::kNone;
}

std::vector<std::string> Detectors(const nlohmann::json& j) {
  std::vector<std::string> out;
  for (auto it = Child(j, "detectors").begin(); it != Child(j, "detectors").end(); ++it) {
    out.push_back(it.key());
  }
  return out;
}

Figure DetectionFigure(const nlohmann::json& dets, const std::vector<std::string>& names) {
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::string> stages;
  for (const auto& d : names) {
    const auto& rates = Child(Child(dets, d.c_str()), "detection_rate");
    for (auto it = rates.begin(); it != rates.end(); ++it) {
      if (std::find(stages.begin(), stages.end(), it.key()) == stages.end())
        stages.push_back(it.key());
      const double r = it->is_number() ? it->get<double>() : NAN;
      const auto& c = Child(Child(Child(dets, d.c_str()), "detection_counts"), it.key().c_str());
      rows.push_back({{"detector", d},
                      {"stage", it.key()},
                      {"rate", Number(r)},
                      {"label", std::isfinite(r) ? fmt::format("{:.0f}", 100 * r) : "-"},
                      {"cycles", fmt::format("{} of {}", Num(NumberAt(c, "detected"), 8),
                                             Num(NumberAt(c, "cycles"), 8))}});
    }
  }
  const nlohmann::json x = {{"field", "stage"},
                            {"type", "nominal"},
                            {"sort", stages},
                            {"title", "fault stage"},
                            {"axis", {{"labelAngle", -40}}}};
  const nlohmann::json y = {
      {"field", "detector"}, {"type", "nominal"}, {"sort", names}, {"title", nullptr}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rect"}, {"stroke", "white"}}},
                    {"encoding",
                     {{"x", x},
                      {"y", y},
                      {"color",
                       {{"field", "rate"},
                        {"type", "quantitative"},
                        {"title", "detected"},
                        {"scale", {{"domain", {0, 1}}, {"scheme", "greens"}}},
                        {"legend", {{"format", ".0%"}}}}},
                      {"tooltip",
                       {{{"field", "detector"}},
                        {{"field", "stage"}},
                        {{"field", "rate"}, {"format", ".1%"}},
                        {{"field", "cycles"}, {"title", "cycles detected"}}}}}}});
  layers.push_back(CellLabelLayer(x, y, "label", "rate", 0.6, 11));
  Figure f;
  f.slug = "detection-rate";
  f.title = "Detection rate per fault stage and detector";
  f.caption =
      "Share of the test cycles of each fault stage in which the detector alarms [%], at "
      "thresholds set for the false-alarm target on held-out healthy cycles.";
  f.spec = TopLevel({{"width", kWidth - 120},
                     {"height", 34 * static_cast<int>(names.size())},
                     {"data", {{"values", rows}}},
                     {"layer", layers}});
  return f;
}

Figure FalseAlarmFigure(const nlohmann::json& dets, const std::vector<std::string>& names,
                        double target) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& d : names) {
    const auto& e = Child(dets, d.c_str());
    const double far = NumberAt(e, "false_alarm_rate");
    rows.push_back(
        {{"detector", d},
         {"rate", Number(far)},
         {"status", std::isfinite(target) && far > target ? "above target" : "within target"},
         {"alarms", fmt::format("{} of {} healthy cycles", Num(NumberAt(e, "false_alarms"), 8),
                                Num(NumberAt(e, "healthy_cycles"), 8))}});
  }
  const nlohmann::json y = {
      {"field", "detector"}, {"type", "nominal"}, {"sort", names}, {"title", nullptr}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"data", {{"values", rows}}},
       {"mark", "bar"},
       {"encoding",
        {{"y", y},
         {"x",
          {{"field", "rate"},
           {"type", "quantitative"},
           {"title", "false-alarm rate on healthy cycles"},
           {"axis", {{"format", ".1%"}}}}},
         {"color",
          {{"field", "status"},
           {"type", "nominal"},
           {"title", nullptr},
           {"scale",
            {{"domain", {"within target", "above target"}}, {"range", {"#2ca02c", "#d62728"}}}}}},
         {"tooltip",
          {{{"field", "detector"}},
           {{"field", "rate"}, {"format", ".1%"}},
           {{"field", "alarms"}}}}}}});
  if (std::isfinite(target)) {
    layers.push_back({{"data", {{"values", {{{"target", Number(target)}}}}}},
                      {"mark", {{"type", "rule"}, {"strokeDash", {6, 3}}, {"strokeWidth", 2}}},
                      {"encoding", {{"x", {{"field", "target"}, {"type", "quantitative"}}}}}});
  }
  Figure f;
  f.slug = "false-alarms";
  f.title = "False-alarm rate against the target";
  f.caption = fmt::format(
      "Share of healthy test cycles with an alarm; dashed: the target {} the "
      "thresholds were set for.",
      Percent(target));
  f.spec = TopLevel(
      {{"width", 560}, {"height", 30 * static_cast<int>(names.size())}, {"layer", layers}});
  return f;
}

Figure ConfusionFigure(const nlohmann::json& dets, const std::vector<std::string>& names) {
  // One heat map (rows: detector x true fault, columns: isolated class) rather than a facet per
  // detector: the same cells, a single view (a facet of six views costs several times more to
  // draw).
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::string> classes, row_order;
  for (const auto& d : names) {
    const auto& c = Child(Child(dets, d.c_str()), "isolation_confusion");
    std::vector<std::string> cls;
    for (const auto& x : Child(c, "classes")) cls.push_back(x.get<std::string>());
    if (classes.empty()) classes = cls;
    const auto& m = Child(c, "matrix");
    for (std::size_t a = 0; a < cls.size() && a < m.size(); ++a) {
      const std::string row = fmt::format("{} · {}", d, cls[a]);
      row_order.push_back(row);
      double total = 0;
      for (const auto& v : m[a]) total += v.get<double>();
      for (std::size_t b = 0; b < cls.size() && b < m[a].size(); ++b) {
        const double n = m[a][b].get<double>();
        rows.push_back({{"row", row},
                        {"detector", d},
                        {"truth", cls[a]},
                        {"predicted", cls[b]},
                        {"count", Number(n)},
                        {"fraction", Number(total > 0 ? n / total : 0.0)}});
      }
    }
  }
  const nlohmann::json x = {{"field", "predicted"},
                            {"type", "nominal"},
                            {"sort", classes},
                            {"title", "isolated as"},
                            {"axis", {{"orient", "top"}, {"labelAngle", 0}}}};
  const nlohmann::json y = {{"field", "row"},
                            {"type", "nominal"},
                            {"sort", row_order},
                            {"title", "detector · true fault"}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "rect"}, {"stroke", "white"}}},
                    {"encoding",
                     {{"x", x},
                      {"y", y},
                      {"color",
                       {{"field", "fraction"},
                        {"type", "quantitative"},
                        {"title", "share of the row"},
                        {"scale", {{"domain", {0, 1}}, {"scheme", "blues"}}}}},
                      {"tooltip",
                       {{{"field", "detector"}},
                        {{"field", "truth"}},
                        {{"field", "predicted"}},
                        {{"field", "count"}}}}}}});
  layers.push_back(CellLabelLayer(x, y, "count", "fraction", 0.5, 11));
  Figure f;
  f.slug = "isolation-confusion";
  f.title = "Isolation confusion per detector";
  f.caption =
      "Detected fault cycles by detector and true fault (rows) and the fault class they were "
      "isolated as (columns); colour: share of the row.";
  f.spec = TopLevel({{"width", 300},
                     {"height", 20 * static_cast<int>(row_order.size())},
                     {"data", {{"values", rows}}},
                     {"layer", layers}});
  return f;
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  const auto& j = in.json;
  const std::string schema = StringAt(j, "schema");
  if (schema != std::string(kSchema) + "1") {
    throw InputError(SourceMark{in.path, 0, 0}, "schema",
                     fmt::format("'{}' is not supported (this report reads {}1)", schema, kSchema));
  }
  Section s;
  const auto& protocol = Child(j, "protocol");
  s.title = "Rig validation: " + in.path;
  s.files = {in.path};
  const double target = NumberAt(protocol, "false_alarm_target");
  s.key.push_back(
      {"protocol", fmt::format("{}, {} fold(s), {} test cycles", StringAt(protocol, "mode"),
                               Num(NumberAt(protocol, "folds"), 8),
                               Num(NumberAt(protocol, "test_cycles"), 8))});
  const auto names = Detectors(j);
  const auto& dets = Child(j, "detectors");
  Table t{
      "Detectors", {"detector", "description", "mean detection rate", "isolation accuracy"}, {}};
  for (const auto& d : names) {
    const auto& e = Child(dets, d.c_str());
    const double far = NumberAt(e, "false_alarm_rate");
    s.key.push_back(
        {fmt::format("{}: false-alarm rate", d), Percent(far),
         std::isfinite(target) ? (far > target ? Status::kFail : Status::kOk) : Status::kInfo,
         "<= " + Percent(target)});
    double sum = 0;
    int n = 0;
    for (const auto& r : Child(e, "detection_rate")) {
      if (r.is_number()) {
        sum += r.get<double>();
        ++n;
      }
    }
    t.rows.push_back({d, StringAt(e, "description"), Percent(n ? sum / n : NAN),
                      Percent(NumberAt(e, "isolation_accuracy"))});
  }
  s.tables.push_back(std::move(t));
  if (names.empty()) {
    s.notes.push_back("no detectors in the file");
    return s;
  }
  s.figures.push_back(DetectionFigure(dets, names));
  s.figures.push_back(FalseAlarmFigure(dets, names, target));
  s.figures.push_back(ConfusionFigure(dets, names));
  return s;
}

}  // namespace rig_section

const SectionType kRigValidationSection = {"rig-validation",
                                           "rig validation JSON (emaphm.validation.rig/1)",
                                           rig_section::Recognise, rig_section::Build};

}  // namespace emaphm::report
