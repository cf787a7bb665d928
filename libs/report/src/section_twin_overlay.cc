// Overlay figures of the rig twin section: recorded cycles and the twin, per condition.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"
#include "twin_overlay.h"
#include "vega.h"

namespace emaphm::report {

namespace {

// The traces of one condition, checked.
struct Traces {
  std::string condition, title;
  std::vector<double> time, twin_e, twin_i;
  std::vector<std::vector<double>> rec_e, rec_i;
};

class Reader {
 public:
  explicit Reader(const Input& in) : in_(in) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    throw InputError(SourceMark{in_.path, 0, 0}, key, message);
  }

  // The array at j[name] as doubles (null -> NaN), of length n when n > 0.
  std::vector<double> Array(const nlohmann::json& j, const std::string& where, const char* name,
                            std::size_t n) const {
    const std::string key = where + "." + name;
    const auto& a = Child(j, name);
    if (!a.is_array()) Fail(key, "missing or not an array");
    if (n > 0 && a.size() != n) {
      Fail(key, fmt::format("has {} samples, time_s has {}", a.size(), n));
    }
    std::vector<double> out;
    out.reserve(a.size());
    for (const auto& v : a) {
      if (!v.is_number() && !v.is_null()) Fail(key, "holds a value that is not a number");
      out.push_back(v.is_number() ? v.get<double>() : NAN);
    }
    return out;
  }

  Traces Condition(const nlohmann::json& c, std::size_t k) const {
    const std::string where = fmt::format("conditions[{}]", k);
    Traces t;
    t.condition = StringAt(c, "condition");
    if (t.condition.empty()) Fail(where + ".condition", "missing or not a string");
    t.title = StringAt(c, "title");
    t.time = Array(c, where, "time_s", 0);
    if (t.time.size() < 2) Fail(where + ".time_s", "needs at least 2 samples");
    for (std::size_t i = 1; i < t.time.size(); ++i) {
      if (!(t.time[i] > t.time[i - 1])) Fail(where + ".time_s", "time is not increasing");
    }
    const std::size_t n = t.time.size();
    const auto& twin = Child(c, "twin");
    t.twin_e = Array(twin, where + ".twin", "position_error_m", n);
    t.twin_i = Array(twin, where + ".twin", "current_A", n);
    const auto& rec = Child(c, "recorded");
    if (!rec.is_array() || rec.empty()) Fail(where + ".recorded", "missing or empty");
    for (std::size_t r = 0; r < rec.size(); ++r) {
      const std::string w = fmt::format("{}.recorded[{}]", where, r);
      t.rec_e.push_back(Array(rec[r], w, "position_error_m", n));
      t.rec_i.push_back(Array(rec[r], w, "current_A", n));
    }
    return t;
  }

 private:
  const Input& in_;
};

// Per sample: minimum, maximum and mean over the recorded cycles.
struct Band {
  std::vector<double> lo, hi, mean;
};

Band BandOf(const std::vector<std::vector<double>>& cycles) {
  const std::size_t n = cycles.front().size();
  Band b{std::vector<double>(n, INFINITY), std::vector<double>(n, -INFINITY),
         std::vector<double>(n, 0.0)};
  for (std::size_t k = 0; k < n; ++k) {
    int count = 0;
    for (const auto& c : cycles) {
      if (std::isnan(c[k])) continue;
      b.lo[k] = std::min(b.lo[k], c[k]);
      b.hi[k] = std::max(b.hi[k], c[k]);
      b.mean[k] += c[k];
      ++count;
    }
    b.mean[k] = count ? b.mean[k] / count : NAN;
    if (!count) b.lo[k] = b.hi[k] = NAN;
  }
  return b;
}

// RMS of a - b over the samples where both are finite.
double RmsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isfinite(a[k]) && std::isfinite(b[k])) {
      s += (a[k] - b[k]) * (a[k] - b[k]);
      ++n;
    }
  }
  return n ? std::sqrt(s / n) : NAN;
}

// One panel: the recorded band (area), the recorded mean and the twin (lines), fields
// <p>_lo, <p>_hi, <p>_mean, <p>_twin of the shared data.
nlohmann::json Panel(const std::string& p, const std::string& y_title, double t_max) {
  const nlohmann::json x = {{"field", "t"},
                            {"type", "quantitative"},
                            {"title", "time in the cycle [s]"},
                            {"scale", {{"domain", {0, Number(t_max)}}, {"nice", false}}}};
  const nlohmann::json colour_scale = {{"domain", {"recorded min-max", "recorded mean", "twin"}},
                                       {"range", {"#c7c7c7", "#555555", "#d62728"}}};
  nlohmann::json layers = nlohmann::json::array();
  layers.push_back({{"mark", {{"type", "area"}, {"opacity", 0.8}}},
                    {"encoding",
                     {{"x", x},
                      {"y",
                       {{"field", p + "_lo"},
                        {"type", "quantitative"},
                        {"title", y_title},
                        {"scale", {{"zero", false}}}}},
                      {"y2", {{"field", p + "_hi"}}},
                      {"color",
                       {{"datum", "recorded min-max"},
                        {"scale", colour_scale},
                        {"title", nullptr},
                        {"legend", {{"orient", "top"}, {"direction", "horizontal"}}}}}}}});
  for (const auto& [field, label, width] :
       {std::tuple{"_mean", "recorded mean", 1.2}, std::tuple{"_twin", "twin", 1.6}}) {
    layers.push_back({{"mark", {{"type", "line"}, {"strokeWidth", width}}},
                      {"encoding",
                       {{"x", x},
                        {"y", {{"field", p + field}, {"type", "quantitative"}}},
                        {"color", {{"datum", label}}}}}});
  }
  return {{"width", kWidth}, {"height", 190}, {"layer", layers}};
}

Figure OverlayFigure(const Traces& t, const Band& e, const Band& i, std::size_t max_points,
                     const std::string& load) {
  const std::size_t n = t.time.size();
  const std::size_t stride = n > max_points ? (n + max_points - 1) / max_points : 1;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < n; k += stride) {
    rows.push_back({{"t", Number(t.time[k])},
                    {"e_lo", Number(1e3 * e.lo[k])},
                    {"e_hi", Number(1e3 * e.hi[k])},
                    {"e_mean", Number(1e3 * e.mean[k])},
                    {"e_twin", Number(1e3 * t.twin_e[k])},
                    {"i_lo", Number(i.lo[k])},
                    {"i_hi", Number(i.hi[k])},
                    {"i_mean", Number(i.mean[k])},
                    {"i_twin", Number(t.twin_i[k])}});
  }
  Figure f;
  f.slug = "overlay-" + t.condition;
  f.title = fmt::format("{}{}: {} recorded cycles and the twin", t.condition, load, t.rec_e.size());
  f.caption = fmt::format(
      "Position error (set point - measured) and drive current over the cycle: grey band, the "
      "minimum to maximum of the {} recorded cycles at each sample; dark grey, their mean; red, "
      "the noise-free twin with the condition's fault model.{}",
      t.rec_e.size(),
      stride > 1 ? fmt::format(" Every {}th of the {} samples shown.", stride, n) : "");
  f.spec = TopLevel({{"data", {{"values", rows}}},
                     {"vconcat",
                      {Panel("e", "position error [mm]", t.time.back()),
                       Panel("i", "drive current [A]", t.time.back())}},
                     {"resolve", {{"scale", {{"color", "shared"}}}}}});
  return f;
}

}  // namespace

void AddOverlays(const Input& in, const ReportOptions& options, Section* s) {
  const std::string schema = StringAt(in.json, "schema");
  if (schema != std::string(kOverlaySchema) + "1") {
    throw InputError(
        SourceMark{in.path, 0, 0}, "schema",
        fmt::format("'{}' is not supported (this report reads {}1)", schema, kOverlaySchema));
  }
  const Reader reader(in);
  const auto& conditions = Child(in.json, "conditions");
  if (!conditions.is_array() || conditions.empty()) {
    reader.Fail("conditions", "missing or empty");
  }
  std::vector<Traces> traces;
  for (std::size_t k = 0; k < conditions.size(); ++k) {
    traces.push_back(reader.Condition(conditions[k], k));
  }
  const double kgf = NumberAt(in.json, "load_kgf");
  const std::string load = std::isfinite(kgf) ? fmt::format(" at {:g} kgf", kgf) : "";
  Table t{
      fmt::format("Overlays{} ({}): twin against the mean of the recorded cycles", load, in.path),
      {"condition", "recorded cycles", "RMS e twin - mean [mm]", "RMS i twin - mean [A]",
       "mean i twin - mean [A]"},
      {}};
  for (const Traces& c : traces) {
    const Band e = BandOf(c.rec_e), i = BandOf(c.rec_i);
    double offset = 0;
    int n = 0;
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      if (std::isfinite(c.twin_i[k]) && std::isfinite(i.mean[k])) {
        offset += c.twin_i[k] - i.mean[k];
        ++n;
      }
    }
    t.rows.push_back({c.condition, std::to_string(c.rec_e.size()),
                      Num(1e3 * RmsDifference(c.twin_e, e.mean), 3),
                      Num(RmsDifference(c.twin_i, i.mean), 3), Num(n ? offset / n : NAN, 3)});
    s->figures.push_back(OverlayFigure(c, e, i, options.max_points, load));
  }
  s->tables.push_back(std::move(t));
}

}  // namespace emaphm::report
