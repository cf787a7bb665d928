// Diagnosis section: the per-window output of `emaphm diagnose run` (HDF5/CSV, metadata
// content "emaphm model-based diagnosis, per-window results"), with its summary JSON
// (--summary-json: detections, thresholds) and, when the simulated run it diagnosed is also an
// input, the fault truth.
//
// Figures: severity estimates with ±2σ bands against the truth; the detection indicators
// against their thresholds with the alarm intervals shaded; the detection timeline.
//
// Truth in severity units (the definitions of docs/diagnosis.md §7, from the simulator's
// truth channels): winding short 1 - (product of the gains + sum of the offsets on
// test.motor.phase_<x>.turns_fraction), largest over the phases; bearing wear the sum of
// fault.test.bearing.friction.offset; position sensor the sum of
// fault.test.sensor.ram_position.bias [m].
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "section.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace diagnosis_section {

constexpr const char* kModes[] = {"winding_short", "bearing_wear", "position_sensor"};
constexpr const char* kIndicators[] = {"winding", "friction", "bias", "gain", "residual"};
// Indicators compared as |value - healthy mean| > h (the others as value - mean > h).
bool TwoSided(const std::string& indicator) { return indicator == "bias" || indicator == "gain"; }

Role Recognise(const Input& in) {
  if (in.is_series) return IsDiagnosisSeries(in.series) ? Role::kPrimary : Role::kNone;
  const auto& j = in.json;
  const bool summary = j.is_object() && j.contains("detections") && j["detections"].is_array() &&
                       j.contains("thresholds") && j.contains("windows");
  return summary ? Role::kCompanion : Role::kNone;
}

// "name.<index>" of a repeated fault counts as "name".
bool TruthName(const std::string& name, const std::string& base) {
  if (name == base) return true;
  return name.size() > base.size() + 1 && name.compare(0, base.size(), base) == 0 &&
         name[base.size()] == '.' &&
         name.find_first_not_of("0123456789", base.size() + 1) == std::string::npos;
}

// Truth severity per mode at every sample of the simulation (see the file comment).
std::vector<std::vector<double>> TruthSignals(const TimeSeries& ts) {
  const std::size_t n = ts.size();
  std::vector<std::vector<double>> out(3, std::vector<double>(n, 0.0));
  for (const char* ph : {"a", "b", "c"}) {
    const std::string base = fmt::format("fault.test.motor.phase_{}.turns_fraction", ph);
    std::vector<double> turns(n, 1.0);
    for (const Channel& c : ts.channels()) {
      const bool gain = TruthName(c.name, base + ".gain"),
                 offset = TruthName(c.name, base + ".offset");
      for (std::size_t k = 0; k < n && (gain || offset); ++k) {
        turns[k] = gain ? turns[k] * c.values[k] : turns[k] + c.values[k];
      }
    }
    for (std::size_t k = 0; k < n; ++k) out[0][k] = std::max(out[0][k], 1.0 - turns[k]);
  }
  for (const Channel& c : ts.channels()) {
    const int m = TruthName(c.name, "fault.test.bearing.friction.offset")    ? 1
                  : TruthName(c.name, "fault.test.sensor.ram_position.bias") ? 2
                                                                             : -1;
    for (std::size_t k = 0; m >= 0 && k < n; ++k)
      out[static_cast<std::size_t>(m)][k] += c.values[k];
  }
  return out;
}

struct Run {
  const TimeSeries* out = nullptr;          // per-window output (null: summary only)
  const nlohmann::json* summary = nullptr;  // summary JSON (null: not given)
  std::vector<std::vector<double>> truth;   // per mode at the window ends (empty: unknown)
  std::vector<double> t;                    // window ends
};

const std::vector<double>* Values(const Run& r, const std::string& name) {
  const Channel* c = r.out->Find(name);
  return c == nullptr ? nullptr : &c->values;
}

// The simulation input the diagnosis read: same canonical path, else the one input with the
// same file name.
const Input* FindTruth(const BuildContext& ctx, const std::string& source, Section* s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path want = fs::weakly_canonical(source, ec);
  const Input* by_name = nullptr;
  int named = 0;
  for (const Input& in : ctx.inputs) {
    if (!IsSimulationSeries(in)) continue;
    if (!ec && fs::weakly_canonical(in.path, ec) == want && !ec) return &in;
    if (fs::path(in.path).filename() == fs::path(source).filename()) {
      by_name = &in;
      ++named;
    }
  }
  if (named == 1) {
    s->notes.push_back(
        fmt::format("truth taken from {}, matched to the diagnosed input '{}' by "
                    "file name",
                    by_name->path, source));
    return by_name;
  }
  s->notes.push_back(
      fmt::format("no truth: the diagnosed run '{}' is not among the inputs "
                  "(pass it to compare estimates with the injected faults)",
                  source));
  return nullptr;
}

std::vector<double> SampleAt(const TimeSeries& ts, const std::vector<double>& v,
                             const std::vector<double>& t) {
  std::vector<double> out;
  out.reserve(t.size());
  for (double x : t) {
    const auto it = std::lower_bound(ts.time().begin(), ts.time().end(), x - 1e-9);
    const std::size_t i =
        std::min<std::size_t>(static_cast<std::size_t>(it - ts.time().begin()), ts.size() - 1);
    out.push_back(v[i]);
  }
  return out;
}

nlohmann::json Columns(
    const std::vector<std::pair<std::string, const std::vector<double>*>>& cols) {
  nlohmann::json row = nlohmann::json::object();
  for (const auto& [name, v] : cols) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : *v) a.push_back(Number(x));
    row[name] = std::move(a);
  }
  return {{"values", nlohmann::json::array({row})}};
}

nlohmann::json Flatten(const std::vector<std::string>& fields) {
  return nlohmann::json::array({{{"flatten", fields}}});
}

nlohmann::json LegendColour(const std::vector<std::string>& domain,
                            const std::vector<std::string>& range) {
  return {{"scale", {{"domain", domain}, {"range", range}}},
          {"legend", {{"orient", "top"}, {"direction", "horizontal"}, {"title", nullptr}}}};
}

Figure SeverityFigure(const Run& r) {
  nlohmann::json panels = nlohmann::json::array();
  const double t0 = r.t.front(), t1 = r.t.back();
  const nlohmann::json x = {{"field", "x"},
                            {"type", "quantitative"},
                            {"title", "time [s]"},
                            {"scale", {{"domain", {Number(t0), Number(t1)}}, {"nice", false}}}};
  const bool truth = !r.truth.empty();
  bool any_tracked = false;
  for (int m = 0; m < 3; ++m) {
    const auto* est = Values(r, fmt::format("diag.severity.{}", kModes[m]));
    const auto* sig = Values(r, fmt::format("diag.severity.{}.sigma", kModes[m]));
    if (est == nullptr || sig == nullptr) continue;
    std::vector<double> lo(est->size()), hi(est->size());
    for (std::size_t k = 0; k < est->size(); ++k) {
      lo[k] = (*est)[k] - 2.0 * (*sig)[k];
      hi[k] = (*est)[k] + 2.0 * (*sig)[k];
    }
    std::vector<std::pair<std::string, const std::vector<double>*>> cols = {
        {"x", &r.t}, {"est", est}, {"lo", &lo}, {"hi", &hi}};
    std::vector<std::string> fields = {"x", "est", "lo", "hi"};
    // The tracked severity (docs/diagnosis.md §4), where the output has it.
    const auto* tracked = Values(r, fmt::format("diag.severity_tracked.{}", kModes[m]));
    if (tracked != nullptr) {
      any_tracked = true;
      cols.emplace_back("tracked", tracked);
      fields.emplace_back("tracked");
    }
    if (truth) {
      cols.emplace_back("truth", &r.truth[static_cast<std::size_t>(m)]);
      fields.emplace_back("truth");
    }
    std::string unit = r.out->Get(fmt::format("diag.severity.{}", kModes[m])).unit;
    if (r.summary != nullptr) {
      const std::string u = StringAt(Child(*r.summary, "severity_units"), kModes[m]);
      if (!u.empty()) unit = u;
    }
    const std::vector<std::string> domain = {"estimate", "±2σ", "tracked", "truth"};
    const auto colour = LegendColour(domain, {"#1f77b4", "#9ecae1", "#d62728", "#222222"});
    nlohmann::json layers = nlohmann::json::array();
    layers.push_back({{"mark", {{"type", "area"}, {"opacity", 0.6}}},
                      {"encoding",
                       {{"x", x},
                        {"y", {{"field", "lo"}, {"type", "quantitative"}, {"title", kModes[m]}}},
                        {"y2", {{"field", "hi"}}},
                        {"color", {{"datum", "±2σ"}}}}}});
    nlohmann::json est_colour = {{"datum", "estimate"}};
    est_colour.update(colour);
    layers.push_back(
        {{"mark", {{"type", "line"}, {"strokeWidth", 1.5}}},
         {"encoding",
          {{"x", x}, {"y", {{"field", "est"}, {"type", "quantitative"}}}, {"color", est_colour}}}});
    if (tracked != nullptr) {
      layers.push_back({{"mark", {{"type", "line"}, {"strokeWidth", 1.5}}},
                        {"encoding",
                         {{"x", x},
                          {"y", {{"field", "tracked"}, {"type", "quantitative"}}},
                          {"color", {{"datum", "tracked"}}}}}});
    }
    if (truth) {
      layers.push_back({{"mark", {{"type", "line"}, {"strokeDash", {5, 3}}, {"strokeWidth", 1.5}}},
                        {"encoding",
                         {{"x", x},
                          {"y", {{"field", "truth"}, {"type", "quantitative"}}},
                          {"color", {{"datum", "truth"}}}}}});
    }
    panels.push_back(
        {{"title", {{"text", fmt::format("{} [{}]", kModes[m], unit)}, {"fontSize", 12}}},
         {"width", kWidth},
         {"height", 120},
         {"data", Columns(cols)},
         {"transform", Flatten(fields)},
         {"layer", layers}});
  }
  Figure f;
  f.slug = "severity";
  f.title = "Severity estimates with ±2σ bands" + std::string(truth ? " against the truth" : "");
  f.caption = fmt::format(
      "Per-window severity estimate (window end times, {} windows) with its "
      "±2σ band{}{}.",
      r.t.size(), any_tracked ? "; red: the tracked severity (given every window so far)" : "",
      truth ? "; dashed: the injected fault in the same units" : "");
  f.spec = TopLevel({{"vconcat", panels}});
  return f;
}

Figure IndicatorFigure(const Run& r, Section* s) {
  nlohmann::json panels = nlohmann::json::array();
  const double t0 = r.t.front(), t1 = r.t.back();
  bool thresholds = false;
  for (const char* ind : kIndicators) {
    const auto* v = Values(r, fmt::format("diag.indicator.{}", ind));
    if (v == nullptr) continue;
    const auto* alarm = Values(r, fmt::format("diag.alarm.{}", ind));
    std::vector<Shade> shades;
    if (alarm != nullptr) {
      shades = ActiveIntervals(
          r.t, [&](std::size_t k) { return (*alarm)[k] > 0.5; }, fmt::format("alarm: {}", ind));
    }
    std::vector<Series> lines = {Series{fmt::format("indicator {}", ind), r.t, *v}};
    const nlohmann::json* th = nullptr;
    if (r.summary != nullptr) th = &Child(Child(*r.summary, "thresholds"), ind);
    if (th != nullptr && th->is_object()) {
      thresholds = true;
      const double mean = NumberAt(*th, "healthy_mean"), h = NumberAt(*th, "threshold");
      lines.push_back(Series{"threshold", {t0, t1}, {mean + h, mean + h}});
      if (TwoSided(ind))
        lines.push_back(Series{"threshold (lower)", {t0, t1}, {mean - h, mean - h}});
    }
    const std::string unit = r.out->Get(fmt::format("diag.indicator.{}", ind)).unit;
    panels.push_back(
        TimePanel(lines, fmt::format("{} [{}]", ind, unit), shades, t0, t1, 90, "#d62728"));
  }
  if (!thresholds) s->notes.push_back("thresholds not shown: the summary JSON was not given");
  Figure f;
  f.slug = "indicators";
  f.title = "Detection indicators against thresholds";
  f.caption =
      "Each deviation indicator per window with its threshold (healthy mean + h; bias and "
      "gain are two-sided, |value - mean| > h). Shaded red: the confirmed alarm "
      "(persistence) is raised.";
  f.spec = TopLevel({{"vconcat", panels}, {"resolve", {{"scale", {{"color", "independent"}}}}}});
  return f;
}

void AddTimelineBars(const std::vector<Shade>& v, const std::string& row, const std::string& what,
                     nlohmann::json* rows) {
  for (const auto& b : v) {
    rows->push_back({{"row", row}, {"x0", Number(b.x0)}, {"x1", Number(b.x1)}, {"what", what}});
  }
}

Figure TimelineFigure(const Run& r, double t0, double t1) {
  nlohmann::json bars = nlohmann::json::array(), marks = nlohmann::json::array();
  std::vector<std::string> order;
  const char* modes[] = {"winding_short", "bearing_wear", "position_sensor", "unknown"};
  for (int m = 0; m < 4; ++m) {
    order.push_back(modes[m]);
    if (r.out != nullptr) {
      if (const auto* v = Values(r, fmt::format("diag.mode.{}", modes[m]))) {
        AddTimelineBars(ActiveIntervals(
                            r.t, [&](std::size_t k) { return (*v)[k] > 0.5; }, ""),
                        modes[m], "isolated", &bars);
      }
    }
    if (m < 3 && !r.truth.empty()) {
      const auto& tr = r.truth[static_cast<std::size_t>(m)];
      const std::string row = fmt::format("truth: {}", modes[m]);
      order.push_back(row);
      AddTimelineBars(ActiveIntervals(
                          r.t, [&](std::size_t k) { return tr[k] > 0.0; }, ""),
                      row, "fault present (truth)", &bars);
    }
  }
  if (r.summary != nullptr) {
    for (const auto& e : Child(*r.summary, "detections")) {
      const std::string mode = StringAt(e, "mode");
      const double cleared = NumberAt(e, "cleared_time_s");
      if (r.out == nullptr) {
        bars.push_back({{"row", mode},
                        {"x0", Number(NumberAt(e, "confirmed_time_s"))},
                        {"x1", Number(std::isfinite(cleared) && cleared >= 0 ? cleared : t1)},
                        {"what", "isolated"}});
      }
      for (const auto& [key, what] :
           {std::pair{"first_exceed_time_s", "first exceedance"},
            std::pair{"confirmed_time_s", "confirmed"}, std::pair{"cleared_time_s", "cleared"}}) {
        const double x = NumberAt(e, key);
        if (std::isfinite(x) && x >= 0)
          marks.push_back({{"row", mode}, {"x", Number(x)}, {"what", what}});
      }
    }
  }
  const nlohmann::json y = {{"field", "row"},
                            {"type", "nominal"},
                            {"sort", order},
                            {"title", nullptr},
                            {"scale", {{"domain", order}}}};
  const nlohmann::json xs = {{"domain", {Number(t0), Number(t1)}}, {"nice", false}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"data", {{"values", bars}}},
       {"mark", {{"type", "bar"}, {"height", 14}}},
       {"encoding",
        {{"x", {{"field", "x0"}, {"type", "quantitative"}, {"title", "time [s]"}, {"scale", xs}}},
         {"x2", {{"field", "x1"}}},
         {"y", y},
         {"color",
          {{"field", "what"},
           {"type", "nominal"},
           {"title", nullptr},
           {"scale",
            {{"domain", {"isolated", "fault present (truth)"}},
             {"range", {"#1f77b4", "#bbbbbb"}}}}}}}}});
  if (!marks.empty()) {
    layers.push_back(
        {{"data", {{"values", marks}}},
         {"mark", {{"type", "point"}, {"filled", true}, {"size", 60}}},
         {"encoding",
          {{"x", {{"field", "x"}, {"type", "quantitative"}, {"scale", xs}}},
           {"y", y},
           {"shape", {{"field", "what"}, {"type", "nominal"}, {"title", nullptr}}},
           {"tooltip", {{{"field", "what"}}, {{"field", "x"}, {"title", "time [s]"}}}}}}});
  }
  Figure f;
  f.slug = "timeline";
  f.title = "Detection timeline";
  f.caption =
      "Intervals in which each mode is isolated; points: first threshold exceedance, "
      "confirmation and clearing of each detection episode (summary JSON); grey: where the "
      "injected fault is present (truth).";
  f.spec = TopLevel({{"width", kWidth},
                     {"height", 26 * static_cast<int>(order.size())},
                     {"layer", layers},
                     {"resolve", {{"scale", {{"color", "independent"}}}}}});
  return f;
}

void SummaryKeys(const nlohmann::json& j, Section* s) {
  s->key.push_back({"windows", fmt::format("{} over {} s", Num(NumberAt(j, "windows"), 8),
                                           Num(NumberAt(j, "duration_s")))});
  const auto& det = Child(j, "detections");
  std::string modes;
  for (const auto& e : det) modes += (modes.empty() ? "" : ", ") + StringAt(e, "mode");
  s->key.push_back(
      {"detection episodes", fmt::format("{}{}", det.size(), modes.empty() ? "" : ": " + modes)});
  std::string iso;
  for (const auto& m : Child(Child(j, "final"), "isolated_modes")) {
    if (m.is_string()) iso += (iso.empty() ? "" : ", ") + m.get<std::string>();
  }
  s->key.push_back({"isolated at the end", iso.empty() ? "none" : iso});
  Table t{"Detection episodes (summary JSON)",
          {"mode", "first exceedance [s]", "confirmed [s]", "cleared [s]", "max severity",
           "max confidence"},
          {}};
  for (const auto& e : det) {
    const double c = NumberAt(e, "cleared_time_s");
    t.rows.push_back({StringAt(e, "mode"), Num(NumberAt(e, "first_exceed_time_s")),
                      Num(NumberAt(e, "confirmed_time_s")), c >= 0 ? Num(c) : "active at end",
                      Num(NumberAt(e, "max_severity")), Num(NumberAt(e, "max_confidence"), 3)});
  }
  if (!t.rows.empty()) s->tables.push_back(std::move(t));
}

// Against the truth: onset, delay, missed detections and false alarms per mode.
void TruthKeys(const Run& r, Section* s) {
  for (int m = 0; m < 3; ++m) {
    const auto& tr = r.truth[static_cast<std::size_t>(m)];
    const auto* iso = Values(r, fmt::format("diag.mode.{}", kModes[m]));
    if (iso == nullptr) continue;
    std::size_t onset = tr.size();
    for (std::size_t k = 0; k < tr.size() && onset == tr.size(); ++k) {
      if (tr[k] > 0.0) onset = k;
    }
    const auto episodes = ActiveIntervals(
        r.t, [&](std::size_t k) { return (*iso)[k] > 0.5; }, "");
    int false_alarms = 0;
    for (const auto& e : episodes) {
      bool fault = false;
      for (std::size_t k = 0; k < r.t.size(); ++k)
        fault = fault || (r.t[k] >= e.x0 && r.t[k] <= e.x1 && tr[k] > 0.0);
      false_alarms += fault ? 0 : 1;
    }
    if (onset < tr.size()) {
      double first = NAN;
      for (std::size_t k = onset; k < tr.size() && std::isnan(first); ++k) {
        if ((*iso)[k] > 0.5) first = r.t[k];
      }
      s->key.push_back(
          {fmt::format("{}: detection delay after onset at {} s", kModes[m], Num(r.t[onset])),
           std::isnan(first) ? "not detected" : Num(first - r.t[onset], 3) + " s",
           std::isnan(first) ? Status::kFail : Status::kOk, "detected"});
    }
    if (false_alarms > 0 || onset < tr.size()) {
      s->key.push_back({fmt::format("{}: false alarm episodes (truth zero)", kModes[m]),
                        fmt::format("{}", false_alarms), false_alarms ? Status::kFail : Status::kOk,
                        "0"});
    }
  }
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  Section s;
  s.files = {in.path};
  Run r;
  std::string source;
  if (in.is_series) {
    r.out = &in.series;
    r.t = in.series.time();
    const auto it = in.series.metadata().find("input");
    source = it == in.series.metadata().end() ? "" : it->second;
    for (std::size_t i = 0; i < ctx.inputs.size(); ++i) {
      const Input& o = ctx.inputs[i];
      if (!ctx.used[i] && Recognise(o) == Role::kCompanion && StringAt(o.json, "input") == source) {
        ctx.used[i] = true;
        r.summary = &o.json;
        s.files.push_back(o.path);
        break;
      }
    }
    if (r.summary == nullptr)
      s.notes.push_back("no summary JSON with the same input was given: no thresholds or episodes");
  } else {
    r.summary = &in.json;
    source = StringAt(in.json, "input");
    s.notes.push_back("per-window output not given: estimates and indicators are not plotted");
  }
  s.title = "Diagnosis: " + (source.empty() ? in.path : source);
  if (r.summary != nullptr) SummaryKeys(*r.summary, &s);
  if (r.out != nullptr && r.t.size() >= 2) {
    if (const Input* truth = source.empty() ? nullptr : FindTruth(ctx, source, &s)) {
      s.files.push_back(truth->path + " (truth)");
      for (auto& v : TruthSignals(truth->series))
        r.truth.push_back(SampleAt(truth->series, v, r.t));
      TruthKeys(r, &s);
    }
    s.figures.push_back(SeverityFigure(r));
    s.figures.push_back(IndicatorFigure(r, &s));
  }
  const double t0 = r.t.empty() ? 0.0 : r.t.front();
  const double t1 = r.t.empty() ? NumberAt(*r.summary, "duration_s") : r.t.back();
  s.figures.push_back(TimelineFigure(r, t0, std::isfinite(t1) ? t1 : 1.0));
  return s;
}

}  // namespace diagnosis_section

const SectionType kDiagnosisSection = {"diagnosis", "diagnosis output (HDF5/CSV) or summary JSON",
                                       diagnosis_section::Recognise, diagnosis_section::Build};

}  // namespace emaphm::report
