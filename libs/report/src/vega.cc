#include "vega.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"

namespace emaphm::report {

std::vector<std::size_t> MinMaxEnvelope(std::span<const double> v, std::size_t max_points) {
  EMAPHM_CHECK(max_points >= 2, "MinMaxEnvelope needs max_points >= 2");
  const std::size_t n = v.size();
  std::vector<std::size_t> out;
  if (n <= max_points) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  const std::size_t buckets = max_points / 2;
  out.reserve(2 * buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
    std::size_t imin = n, imax = n;
    for (std::size_t i = lo; i < hi; ++i) {
      if (std::isnan(v[i])) continue;
      if (imin == n || v[i] < v[imin]) imin = i;
      if (imax == n || v[i] > v[imax]) imax = i;
    }
    if (imin == n) {
      out.push_back(lo);
    } else if (imin == imax) {
      out.push_back(imin);
    } else {
      out.push_back(std::min(imin, imax));
      out.push_back(std::max(imin, imax));
    }
  }
  return out;
}

double Round6(double v) {
  if (!std::isfinite(v)) return v;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}

nlohmann::json Number(double v) { return JsonNumber(Round6(v)); }

Series Decimate(std::string name, std::span<const double> x, std::span<const double> y,
                std::size_t max_points, bool* decimated) {
  EMAPHM_CHECK(x.size() == y.size(), "Decimate: x and y differ in length");
  Series s;
  s.name = std::move(name);
  const std::vector<std::size_t> keep = MinMaxEnvelope(y, max_points);
  if (decimated != nullptr && keep.size() < y.size()) *decimated = true;
  s.x.reserve(keep.size());
  s.y.reserve(keep.size());
  for (std::size_t i : keep) {
    s.x.push_back(x[i]);
    s.y.push_back(y[i]);
  }
  return s;
}

nlohmann::json SeriesData(const std::vector<Series>& series) {
  nlohmann::json rows = nlohmann::json::array();
  for (const Series& s : series) {
    nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
    for (double v : s.x) xs.push_back(Number(v));
    for (double v : s.y) ys.push_back(Number(v));
    rows.push_back({{"series", s.name}, {"x", std::move(xs)}, {"y", std::move(ys)}});
  }
  return {{"values", std::move(rows)}};
}

nlohmann::json FlattenXY() { return nlohmann::json::array({{{"flatten", {"x", "y"}}}}); }

std::string DecimationNote(std::size_t samples, std::size_t max_points) {
  return fmt::format(
      "Decimated for display: {} samples per series reduced to at most {} points by a min/max "
      "envelope (the minimum and maximum of each of {} consecutive-sample buckets are kept, so "
      "peaks survive).",
      samples, max_points, max_points / 2);
}

nlohmann::json TopLevel(nlohmann::json body) {
  nlohmann::json spec = {
      {"background", "white"},
      {"padding", 6},
      {"config",
       {{"font", "sans-serif"},
        {"view", {{"stroke", "#ccc"}}},
        {"axis", {{"labelFontSize", 11}, {"titleFontSize", 12}, {"gridColor", "#e6e6e6"}}},
        {"legend", {{"labelFontSize", 11}, {"titleFontSize", 12}, {"labelLimit", 320}}},
        {"title", {{"fontSize", 13}, {"anchor", "start"}}}}}};
  for (auto it = body.begin(); it != body.end(); ++it) spec[it.key()] = it.value();
  return spec;
}

const char* RegionColour(const std::string& region) {
  if (region == "high" || region == "alarm" || region == "fail") return "#d62728";
  if (region == "medium" || region == "warning") return "#ff9f1c";
  if (region == "low" || region == "ok" || region == "pass") return "#2ca02c";
  return "#9e9e9e";
}

nlohmann::json CellLabelLayer(const nlohmann::json& x, const nlohmann::json& y,
                              const char* text_field, const char* shade_field, double threshold,
                              int font_size) {
  const std::string test = fmt::format("datum.{} > {}", shade_field, threshold);
  return {{"mark", {{"type", "text"}, {"fontSize", font_size}}},
          {"encoding",
           {{"x", x},
            {"y", y},
            {"text", {{"field", text_field}}},
            {"color", {{"condition", {{"test", test}, {"value", "white"}}}, {"value", "#111"}}}}}};
}

nlohmann::json RegionScale(const std::vector<std::string>& domain) {
  nlohmann::json range = nlohmann::json::array();
  for (const auto& d : domain) range.push_back(RegionColour(d));
  return {{"domain", domain}, {"range", range}};
}

}  // namespace emaphm::report

namespace emaphm::report {

nlohmann::json TimePanel(const std::vector<Series>& series, const std::string& y_title,
                         const std::vector<Shade>& shades, double x0, double x1, int height,
                         const char* shade_colour) {
  const nlohmann::json x_scale = {{"domain", {Number(x0), Number(x1)}}, {"nice", false}};
  nlohmann::json layers = nlohmann::json::array();
  if (!shades.empty()) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& s : shades) {
      rows.push_back({{"x0", Number(s.x0)}, {"x1", Number(s.x1)}, {"label", s.label}});
    }
    layers.push_back({{"data", {{"values", rows}}},
                      {"mark", {{"type", "rect"}, {"color", shade_colour}, {"opacity", 0.18}}},
                      {"encoding",
                       {{"x", {{"field", "x0"}, {"type", "quantitative"}, {"scale", x_scale}}},
                        {"x2", {{"field", "x1"}}},
                        {"tooltip", {{"field", "label"}, {"type", "nominal"}}}}}});
  }
  layers.push_back(
      {{"data", SeriesData(series)},
       {"transform", FlattenXY()},
       {"mark", {{"type", "line"}, {"strokeWidth", 1.2}, {"clip", true}}},
       {"encoding",
        {{"x",
          {{"field", "x"}, {"type", "quantitative"}, {"title", "time [s]"}, {"scale", x_scale}}},
         {"y",
          {{"field", "y"},
           {"type", "quantitative"},
           {"title", y_title},
           {"scale", {{"zero", false}}}}},
         {"color",
          {{"field", "series"},
           {"type", "nominal"},
           {"title", nullptr},
           {"legend", {{"orient", "top"}, {"direction", "horizontal"}}}}}}}});
  return {{"width", kWidth}, {"height", height}, {"layer", layers}};
}

}  // namespace emaphm::report
