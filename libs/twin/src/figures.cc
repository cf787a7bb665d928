#include "emaphm/twin/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/twin/figures_json.h"

namespace emaphm::twin {
namespace {

constexpr double kWidth = 720, kPanel = 220, kLeft = 70, kRight = 20, kTop = 40, kGap = 50;

using Signal = std::function<double(const validation::RigCycle&, std::size_t)>;

struct Panel {
  std::string label;
  Signal value;
  double top = 0.0;
};

std::string Polyline(const validation::RigCycle& c, const Signal& f, double t_max, double lo,
                     double hi, double top, const char* style) {
  std::string pts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double x = kLeft + (kWidth - kLeft - kRight) * c.time[k] / t_max;
    const double y = top + kPanel * (1.0 - (f(c, k) - lo) / (hi - lo));
    pts += fmt::format("{:.1f},{:.1f} ", x, y);
  }
  return fmt::format("<polyline fill=\"none\" {} points=\"{}\"/>\n", style, pts);
}

std::string Axes(const Panel& p, double lo, double hi, double t_max) {
  std::string out = fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", kLeft,
      p.top, kWidth - kLeft - kRight, kPanel);
  for (int i = 0; i <= 4; ++i) {
    const double v = lo + (hi - lo) * i / 4.0;
    const double y = p.top + kPanel * (1.0 - i / 4.0);
    out += fmt::format("<text x=\"{}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">{:.3g}</text>\n",
                       kLeft - 5, y + 4, v);
  }
  for (int s = 0; s <= static_cast<int>(t_max); s += 2) {
    const double x = kLeft + (kWidth - kLeft - kRight) * s / t_max;
    out += fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>\n",
                       x, p.top + kPanel + 14, s);
  }
  out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"12\">{}</text>\n", kLeft, p.top - 6, p.label);
  return out;
}

}  // namespace

std::string OverlaySvg(const OverlayTraces& traces) {
  EMAPHM_CHECK(traces.simulated != nullptr && !traces.recorded.empty(), "overlay needs both traces");
  const std::size_t n = traces.simulated->size();
  for (const auto* c : traces.recorded) EMAPHM_CHECK(c->size() == n, "overlay: cycles differ in length");
  const double t_max = traces.simulated->time.back();
  const Panel panels[] = {
      {"position error [mm]", [](const validation::RigCycle& c, std::size_t k) { return 1e3 * (c.set_point[k] - c.position[k]); }, kTop},
      {"drive current [A]", [](const validation::RigCycle& c, std::size_t k) { return c.current[k]; }, kTop + kPanel + kGap}};
  const double height = kTop + 2 * kPanel + kGap + 40;
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\">\n"
      "<text x=\"{}\" y=\"20\" font-size=\"14\">{}</text>\n", kWidth, height, kLeft, traces.title);
  for (const auto& p : panels) {
    double lo = 1e300, hi = -1e300;
    auto extend = [&](const validation::RigCycle& c) {
      for (std::size_t k = 0; k < n; ++k) {
        lo = std::min(lo, p.value(c, k));
        hi = std::max(hi, p.value(c, k));
      }
    };
    for (const auto* c : traces.recorded) extend(*c);
    extend(*traces.simulated);
    const double pad = 0.05 * (hi - lo + 1e-12);
    lo -= pad;
    hi += pad;
    out += Axes(p, lo, hi, t_max);
    for (const auto* c : traces.recorded) {
      out += Polyline(*c, p.value, t_max, lo, hi, p.top, "stroke=\"#999\" stroke-width=\"0.6\" stroke-opacity=\"0.6\"");
    }
    out += Polyline(*traces.simulated, p.value, t_max, lo, hi, p.top, "stroke=\"#c0392b\" stroke-width=\"1.6\"");
  }
  out += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\">time [s]; grey: recorded cycles; red: twin (noise-free)</text>\n</svg>\n",
                     kLeft, height - 8);
  return out;
}

namespace {

// v to 6 significant digits (the text "%.6g" prints): the sensors resolve far less, and the
// file stays a third of the size of the shortest round-trip text.
nlohmann::json Rounded(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return JsonNumber(std::strtod(buf, nullptr));
}

nlohmann::json Traces(const validation::RigCycle& c) {
  nlohmann::json e = nlohmann::json::array(), i = nlohmann::json::array();
  for (std::size_t k = 0; k < c.size(); ++k) {
    e.push_back(Rounded(c.set_point[k] - c.position[k]));
    i.push_back(Rounded(c.current[k]));
  }
  return {{"position_error_m", std::move(e)}, {"current_A", std::move(i)}};
}

}  // namespace

nlohmann::json OverlayJson(const std::vector<OverlayTraces>& conditions,
                           const OverlaySource& source) {
  nlohmann::json out = {{"schema", "emaphm.twin.overlay/1"},
                        {"rig", source.rig},
                        {"data", source.data},
                        {"load_N", Rounded(source.load)},
                        {"load_kgf", Rounded(source.load / 9.80665)},
                        {"units", {{"time", "s"}, {"position_error", "m"}, {"current", "A"}}},
                        {"position_error", "set point - measured position"},
                        {"twin", "noise-free simulation with the condition's fault model"}};
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : conditions) {
    EMAPHM_CHECK(t.simulated != nullptr && !t.recorded.empty(), "overlay needs both traces");
    const std::size_t n = t.simulated->size();
    nlohmann::json time = nlohmann::json::array(), recorded = nlohmann::json::array();
    for (double v : t.simulated->time) time.push_back(Rounded(v));
    for (const auto* c : t.recorded) {
      EMAPHM_CHECK(c->size() == n, "overlay: cycles differ in length");
      nlohmann::json r = {{"run", c->run}, {"cycle", c->cycle}, {"source", c->source},
                          {"first_line", c->first_line}};
      r.update(Traces(*c));
      recorded.push_back(std::move(r));
    }
    list.push_back({{"condition", t.condition},
                    {"title", t.title},
                    {"time_s", std::move(time)},
                    {"twin", Traces(*t.simulated)},
                    {"recorded", std::move(recorded)}});
  }
  out["conditions"] = std::move(list);
  return out;
}

}  // namespace emaphm::twin
