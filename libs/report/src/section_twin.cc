// Rig twin section: `emaphm twin check --json` / `emaphm twin tune --json` (schema
// emaphm.twin.tuning/1) with the overlays of `emaphm twin figures --json` (schema
// emaphm.twin.overlay/1) joining it (docs/twin.md, docs/formats.md).
//
// Tables and figures: the check (RMS of twin - recorded against the run-to-run scatter per load
// and movement, their ratio against the 2x target), the tuned parameters, the run-to-run drift
// of the healthy steady current (per-run means about the training mean, the training trend
// extended to the test runs), and one overlay per condition (section_twin_overlay.cc).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "emaphm/core/error.h"
#include "section.h"
#include "twin_overlay.h"
#include "vega.h"

namespace emaphm::report {

// Named rather than anonymous: the sections share helper names (Recognise, Build, ...)
// and are compiled together in unity builds (EMAPHM_UNITY_BUILD).
namespace twin_section {

constexpr const char* kTuningSchema = "emaphm.twin.tuning/";
constexpr double kRatioTarget = 2.0;  // issue 19: healthy-trace RMS within 2x the scatter
constexpr double kKgf = 9.80665;      // N per kgf

Role Recognise(const Input& in) {
  if (in.is_series) return Role::kNone;
  const std::string schema = StringAt(in.json, "schema");
  if (schema.rfind(kTuningSchema, 0) == 0) return Role::kPrimary;
  if (schema.rfind(kOverlaySchema, 0) == 0) return Role::kCompanion;
  return Role::kNone;
}

void RequireVersion(const Input& in, const char* prefix) {
  const std::string schema = StringAt(in.json, "schema");
  if (schema != std::string(prefix) + "1") {
    throw InputError(SourceMark{in.path, 0, 0}, "schema",
                     fmt::format("'{}' is not supported (this report reads {}1)", schema, prefix));
  }
}

// "2.39 (> 2)" for a ratio above the target.
std::string RatioText(double r) {
  return r > kRatioTarget ? fmt::format("{} (> {:g})", Num(r, 3), kRatioTarget) : Num(r, 3);
}

// One check row as read from the file.
struct CheckRow {
  double load_kgf, e_twin, e_scatter, i_twin, i_scatter;
  std::string movement;
  int cycles;
  [[nodiscard]] std::string Label() const { return fmt::format("{:g} kgf {}", load_kgf, movement); }
};

std::vector<CheckRow> ReadCheck(const Input& in) {
  const auto& check = Child(in.json, "check");
  if (!check.is_array()) {
    throw InputError(SourceMark{in.path, 0, 0}, "check", "missing or not an array");
  }
  std::vector<CheckRow> rows;
  for (std::size_t k = 0; k < check.size(); ++k) {
    const auto& c = check[k];
    const auto& e = Child(c, "position_error_m");
    const auto& i = Child(c, "current_A");
    const std::string movement = StringAt(c, "movement");
    if (movement.empty() || !e.is_object() || !i.is_object()) {
      throw InputError(SourceMark{in.path, 0, 0}, fmt::format("check[{}]", k),
                       "needs 'movement', 'position_error_m' and 'current_A'");
    }
    rows.push_back({std::round(NumberAt(c, "load_N") / kKgf), NumberAt(e, "twin_rms"),
                    NumberAt(e, "scatter_rms"), NumberAt(i, "twin_rms"), NumberAt(i, "scatter_rms"),
                    movement, static_cast<int>(std::lround(std::max(0.0, NumberAt(c, "cycles"))))});
  }
  return rows;
}

// Key figure for the largest ratio of one quantity, with where it is.
KeyFigure LargestRatio(const std::vector<CheckRow>& rows, const char* what, bool current) {
  double worst = NAN;
  std::string where;
  int within = 0;
  for (const auto& r : rows) {
    const double q = current ? r.i_twin / r.i_scatter : r.e_twin / r.e_scatter;
    if (q <= kRatioTarget) ++within;
    if (std::isfinite(q) && !(q <= worst)) {
      worst = q;
      where = r.Label();
    }
  }
  return {
      fmt::format("{}: largest RMS ratio twin / scatter", what),
      fmt::format("{} ({}; {} of {} cells within)", Num(worst, 3), where, within, rows.size()),
      std::isfinite(worst) ? (worst > kRatioTarget ? Status::kFail : Status::kOk) : Status::kInfo,
      fmt::format("<= {:g}", kRatioTarget)};
}

Figure RatioFigure(const std::vector<CheckRow>& rows) {
  nlohmann::json values = nlohmann::json::array();
  std::vector<std::string> order;
  for (const auto& r : rows) {
    order.push_back(r.Label());
    values.push_back({{"cell", r.Label()},
                      {"quantity", "position error"},
                      {"ratio", Number(r.e_twin / r.e_scatter)},
                      {"twin", Number(1e3 * r.e_twin)},
                      {"scatter", Number(1e3 * r.e_scatter)},
                      {"unit", "mm"}});
    values.push_back({{"cell", r.Label()},
                      {"quantity", "current"},
                      {"ratio", Number(r.i_twin / r.i_scatter)},
                      {"twin", Number(r.i_twin)},
                      {"scatter", Number(r.i_scatter)},
                      {"unit", "A"}});
  }
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"data", {{"values", values}}},
       {"mark", "bar"},
       {"encoding",
        {{"y", {{"field", "cell"}, {"type", "nominal"}, {"sort", order}, {"title", nullptr}}},
         {"yOffset", {{"field", "quantity"}, {"sort", {"position error", "current"}}}},
         {"x", {{"field", "ratio"}, {"type", "quantitative"}, {"title", "RMS twin / RMS scatter"}}},
         {"color",
          {{"field", "quantity"},
           {"type", "nominal"},
           {"title", nullptr},
           {"scale",
            {{"domain", {"position error", "current"}}, {"range", {"#1f77b4", "#ff7f0e"}}}},
           {"legend", {{"orient", "top"}}}}},
         {"tooltip",
          {{{"field", "cell"}},
           {{"field", "quantity"}},
           {{"field", "ratio"}, {"format", ".2f"}},
           {{"field", "twin"}, {"title", "RMS twin - recorded"}},
           {{"field", "scatter"}, {"title", "RMS run-to-run scatter"}},
           {{"field", "unit"}}}}}}});
  layers.push_back(
      {{"data", {{"values", {{{"target", kRatioTarget}}}}}},
       {"mark",
        {{"type", "rule"}, {"color", "#d62728"}, {"strokeDash", {6, 3}}, {"strokeWidth", 2}}},
       {"encoding", {{"x", {{"field", "target"}, {"type", "quantitative"}}}}}});
  Figure f;
  f.slug = "check-ratio";
  f.title = "Twin against the run-to-run scatter (healthy check runs)";
  f.caption = fmt::format(
      "RMS of recorded - twin (noise-free) per load and movement over the check runs' healthy "
      "cycles, divided by the RMS of the same cycles about the mean of the training runs' "
      "cycles; dashed: the target {:g}x.",
      kRatioTarget);
  f.spec =
      TopLevel({{"width", 560}, {"height", 34 * static_cast<int>(rows.size())}, {"layer", layers}});
  return f;
}

Table CheckTable(const std::vector<CheckRow>& rows) {
  Table t{"Check: RMS of recorded - twin against the run-to-run scatter",
          {"load [kgf]", "movement", "cycles", "e twin [mm]", "e scatter [mm]", "ratio",
           "i twin [A]", "i scatter [A]", "ratio"},
          {}};
  for (const auto& r : rows) {
    t.rows.push_back({fmt::format("{:g}", r.load_kgf), r.movement, std::to_string(r.cycles),
                      Num(1e3 * r.e_twin, 3), Num(1e3 * r.e_scatter, 3),
                      RatioText(r.e_twin / r.e_scatter), Num(r.i_twin, 3), Num(r.i_scatter, 3),
                      RatioText(r.i_twin / r.i_scatter)});
  }
  return t;
}

void AddParameters(const nlohmann::json& j, Section* s) {
  const auto& params = Child(j, "parameters");
  if (!params.is_object() || params.empty()) return;
  Table t{"Tuned parameters", {"parameter", "start", "tuned"}, {}};
  for (auto it = params.begin(); it != params.end(); ++it) {
    t.rows.push_back({it.key(), Num(NumberAt(*it, "initial"), 6), Num(NumberAt(*it, "value"), 6)});
  }
  s->tables.push_back(std::move(t));
  s->key.push_back(
      {"tuning",
       fmt::format("{} iterations, cost {} -> {}", Num(NumberAt(j, "iterations"), 8),
                   Num(NumberAt(j, "initial_cost"), 6), Num(NumberAt(j, "final_cost"), 6))});
}

std::vector<int> Runs(const nlohmann::json& j) {
  std::vector<int> out;
  for (const auto& r : j) {
    if (r.is_number_integer()) out.push_back(r.get<int>());
  }
  return out;
}

// "baseline.extension.current.steady" -> "extension".
std::string Movement(const std::string& feature) {
  const std::size_t a = feature.find('.'), b = feature.find('.', a + 1);
  return a == std::string::npos || b == std::string::npos ? feature
                                                          : feature.substr(a + 1, b - a - 1);
}

// The drift table and figure: each run's steady current about the training runs' mean, the
// least-squares trend over the training runs (through their mean run and mean value) extended
// over every run.
void AddDrift(const nlohmann::json& j, Section* s) {
  const auto& drift = Child(j, "drift");
  const std::vector<int> train = Runs(Child(j, "train_runs"));
  if (!drift.is_array() || drift.empty()) {
    s->notes.push_back("no run-to-run drift in the file (written by emaphm twin check --json)");
    return;
  }
  Table t{"Run-to-run drift of the healthy steady current",
          {"load [kgf]", "movement", "steady current per run [A]", "trend [A/run]",
           "test RMS about mean [A]", "about trend [A]"},
          {}};
  nlohmann::json points = nlohmann::json::array(), trend = nlohmann::json::array();
  std::vector<std::string> order;
  for (const auto& d : drift) {
    const std::string series = fmt::format("{:g} kgf {}", std::round(NumberAt(d, "load_n") / kKgf),
                                           Movement(StringAt(d, "feature")));
    order.push_back(series);
    const std::vector<int> runs = Runs(Child(d, "runs"));
    const auto& means = Child(d, "run_means");
    double sx = 0, sy = 0;
    int n = 0;
    std::string per_run;
    for (std::size_t k = 0; k < runs.size() && k < means.size(); ++k) {
      const double y = means[k].is_number() ? means[k].get<double>() : NAN;
      per_run += fmt::format("{}{}:{}", k ? " " : "", runs[k], Num(y, 4));
      if (std::find(train.begin(), train.end(), runs[k]) != train.end() && std::isfinite(y)) {
        sx += runs[k];
        sy += y;
        ++n;
      }
    }
    const double slope = NumberAt(d, "slope_per_run");
    t.rows.push_back({fmt::format("{:g}", std::round(NumberAt(d, "load_n") / kKgf)),
                      Movement(StringAt(d, "feature")), per_run,
                      fmt::format("{} ± {}", Num(slope, 2), Num(NumberAt(d, "slope_se"), 2)),
                      Num(NumberAt(d, "test_rms_about_mean"), 3),
                      Num(NumberAt(d, "test_rms_about_trend"), 3)});
    if (n == 0) continue;
    const double x_mean = sx / n, mean = sy / n;
    for (std::size_t k = 0; k < runs.size() && k < means.size(); ++k) {
      const bool training = std::find(train.begin(), train.end(), runs[k]) != train.end();
      const double y = means[k].is_number() ? means[k].get<double>() : NAN;
      points.push_back({{"series", series},
                        {"run", runs[k]},
                        {"dev", Number(1e3 * (y - mean))},
                        {"current", Number(y)},
                        {"set", training ? "training" : "test"}});
      trend.push_back({{"series", series},
                       {"run", runs[k]},
                       {"dev", Number(1e3 * slope * (runs[k] - x_mean))}});
    }
  }
  s->tables.push_back(std::move(t));
  if (points.empty()) {
    s->notes.push_back("drift: no training run ('train_runs') in the file's runs; no figure");
    return;
  }
  const nlohmann::json colour = {
      {"field", "series"}, {"type", "nominal"}, {"sort", order}, {"title", nullptr}};
  const nlohmann::json x = {{"field", "run"},
                            {"type", "quantitative"},
                            {"title", "run"},
                            {"axis", {{"tickMinStep", 1}, {"format", "d"}}}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back(
      {{"data", {{"values", trend}}},
       {"mark", {{"type", "line"}, {"strokeDash", {5, 3}}, {"strokeWidth", 1.2}}},
       {"encoding",
        {{"x", x}, {"y", {{"field", "dev"}, {"type", "quantitative"}}}, {"color", colour}}}});
  layers.push_back(
      {{"data", {{"values", points}}},
       {"mark", {{"type", "point"}, {"size", 60}, {"strokeWidth", 2}}},
       {"encoding",
        {{"x", x},
         {"y",
          {{"field", "dev"},
           {"type", "quantitative"},
           {"title", "steady current - training mean [mA]"}}},
         {"color", colour},
         {"shape",
          {{"field", "set"},
           {"type", "nominal"},
           {"title", nullptr},
           {"scale", {{"domain", {"training", "test"}}, {"range", {"circle", "square"}}}},
           {"legend", nullptr}}},  // said in the caption: the legend symbols take no colour
         {"fill",
          {{"condition", {{"test", "datum.set === 'training'"}, {"value", "white"}}},
           {"field", "series"},
           {"type", "nominal"},
           {"sort", order},
           {"legend", nullptr}}},
         {"tooltip",
          {{{"field", "series"}},
           {{"field", "run"}},
           {{"field", "current"}, {"title", "A"}},
           {{"field", "set"}}}}}}});
  Figure f;
  f.slug = "drift";
  f.title = "Run-to-run drift of the healthy steady current";
  f.caption =
      "Mean steady drive current of each run's healthy cycles (last 3.2 s of each movement) "
      "minus the training runs' mean, per load and movement; open circles: training runs, "
      "filled squares: held-out test runs; dashed: the least-squares trend over the training runs, "
      "extended.";
  f.spec = TopLevel({{"width", 560}, {"height", 260}, {"layer", layers}});
  s->figures.push_back(std::move(f));
}

// The rig file names of two twin outputs match (same file name; the paths are as typed).
bool SameRig(const nlohmann::json& a, const nlohmann::json& b) {
  const std::string ra = StringAt(a, "rig"), rb = StringAt(b, "rig");
  return !ra.empty() &&
         std::filesystem::path(ra).filename() == std::filesystem::path(rb).filename();
}

Section BuildTuning(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  RequireVersion(in, kTuningSchema);
  const auto& j = in.json;
  Section s;
  s.title = "Rig twin: " + in.path;
  s.files = {in.path};
  const std::vector<CheckRow> rows = ReadCheck(in);
  s.key.push_back({"rig configuration", StringAt(j, "rig")});
  s.key.push_back(
      {"check", fmt::format("healthy runs {} against the scatter about runs {}",
                            Child(j, "check_runs").dump(), Child(j, "train_runs").dump())});
  s.key.push_back(LargestRatio(rows, "position error", false));
  s.key.push_back(LargestRatio(rows, "current", true));
  s.tables.push_back(CheckTable(rows));
  if (!rows.empty()) s.figures.push_back(RatioFigure(rows));
  AddParameters(j, &s);
  AddDrift(j, &s);
  bool overlays = false;
  for (std::size_t k = 0; k < ctx.inputs.size(); ++k) {
    const Input& o = ctx.inputs[k];
    if (ctx.used[k] || Recognise(o) != Role::kCompanion || !SameRig(j, o.json)) continue;
    ctx.used[k] = true;
    s.files.push_back(o.path);
    if (StringAt(j, "rig") != StringAt(o.json, "rig")) {
      s.notes.push_back(fmt::format("{}: paired by the rig file name ({} here, {} there)", o.path,
                                    StringAt(j, "rig"), StringAt(o.json, "rig")));
    }
    AddOverlays(o, ctx.options, &s);
    overlays = true;
  }
  if (!overlays) {
    s.notes.push_back(
        "no overlay data for this rig (emaphm twin figures --json): recorded and twin traces "
        "not shown");
  }
  return s;
}

Section Build(const BuildContext& ctx, std::size_t index) {
  const Input& in = ctx.inputs[index];
  if (Recognise(in) == Role::kPrimary) return BuildTuning(ctx, index);
  Section s;
  s.title = "Rig twin: " + in.path;
  s.files = {in.path};
  s.key.push_back({"rig configuration", StringAt(in.json, "rig")});
  s.notes.push_back(
      "no twin check for this rig (emaphm twin check --json): the check table and the drift "
      "are not shown");
  AddOverlays(in, ctx.options, &s);
  return s;
}

}  // namespace twin_section

const SectionType kTwinSection = {
    "twin", "twin check JSON (emaphm.twin.tuning/1) or twin overlay JSON (emaphm.twin.overlay/1)",
    twin_section::Recognise, twin_section::Build};

}  // namespace emaphm::report
