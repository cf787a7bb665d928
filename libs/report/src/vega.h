#pragma once
// Building blocks for the Vega-Lite figures: min/max envelope decimation of long series,
// rounding to fixed significant digits (deterministic, compact text), columnar series data
// (one row per series holding arrays, expanded by a `flatten` transform in the spec), and
// the shared look (size, fonts, colours) every figure uses.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace emaphm::report {

/// Indices of `v` kept by a min/max envelope: the samples are split into max_points/2 buckets
/// of consecutive samples, and the minimum and maximum of each bucket are kept in time order
/// (one index when they coincide; the first index of a bucket holding only NaN, so the gap
/// stays visible). Every local peak that is a bucket extreme survives, in particular the global
/// minimum and maximum. Returns every index when v.size() <= max_points. max_points >= 2.
[[nodiscard]] std::vector<std::size_t> MinMaxEnvelope(std::span<const double> v,
                                                      std::size_t max_points);

/// v rounded to 6 significant digits (exactly what "%.6g" prints); NaN stays NaN.
[[nodiscard]] double Round6(double v);
/// Round6(v) as JSON, null when not finite.
[[nodiscard]] nlohmann::json Number(double v);

/// One plotted series: name, x and y (same length).
struct Series {
  std::string name;
  std::vector<double> x, y;
};

/// Decimates (x, y) with MinMaxEnvelope on y; `decimated` is set when points were dropped.
[[nodiscard]] Series Decimate(std::string name, std::span<const double> x,
                              std::span<const double> y, std::size_t max_points, bool* decimated);

/// Columnar data {"values": [{"series": name, "x": [...], "y": [...]}, ...]}; the spec expands
/// it with FlattenXY().
[[nodiscard]] nlohmann::json SeriesData(const std::vector<Series>& series);
/// The transform that turns SeriesData rows into one row per point.
[[nodiscard]] nlohmann::json FlattenXY();

/// The caption sentence for decimated series.
[[nodiscard]] std::string DecimationNote(std::size_t samples, std::size_t max_points);

/// Width of a full-width figure's plotting area [px].
inline constexpr int kWidth = 760;

/// Top-level spec with the shared config (fonts, axis style, no actions) and `body` merged in.
[[nodiscard]] nlohmann::json TopLevel(nlohmann::json body);

/// Colour of a risk region or status: high/alarm/fail red, medium/warning amber, low/ok/pass
/// green.
[[nodiscard]] const char* RegionColour(const std::string& region);
/// The text layer of a heat map: `text_field` printed in each cell at (x, y), white where
/// datum.<shade_field> > threshold (dark cells) and near-black elsewhere.
[[nodiscard]] nlohmann::json CellLabelLayer(const nlohmann::json& x, const nlohmann::json& y,
                                            const char* text_field, const char* shade_field,
                                            double threshold, int font_size);

/// Scale mapping the given region names to RegionColour.
[[nodiscard]] nlohmann::json RegionScale(const std::vector<std::string>& domain);

}  // namespace emaphm::report

namespace emaphm::report {

/// A shaded time interval [x0, x1] (fault active, alarm raised), labelled for the tooltip.
struct Shade {
  double x0 = 0.0, x1 = 0.0;
  std::string label;
};

/// Intervals where `active(i)` holds for consecutive samples of `t`, each from the first active
/// sample to the first inactive one (or the last sample). At most `max_intervals`: later ones
/// are merged into the last.
template <typename Pred>
[[nodiscard]] std::vector<Shade> ActiveIntervals(std::span<const double> t, Pred active,
                                                 const std::string& label,
                                                 std::size_t max_intervals = 200) {
  std::vector<Shade> out;
  std::size_t i = 0;
  while (i < t.size()) {
    if (!active(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < t.size() && active(j)) ++j;
    const double end = j < t.size() ? t[j] : t.back();
    if (out.size() < max_intervals) {
      out.push_back({t[i], end, label});
    } else {
      out.back().x1 = end;
    }
    i = j;
  }
  return out;
}

/// One panel of lines against time: optional shaded intervals behind, one colour per series,
/// x domain [x0, x1] in seconds.
[[nodiscard]] nlohmann::json TimePanel(const std::vector<Series>& series,
                                       const std::string& y_title, const std::vector<Shade>& shades,
                                       double x0, double x1, int height,
                                       const char* shade_colour = "#ff7f0e");

}  // namespace emaphm::report
