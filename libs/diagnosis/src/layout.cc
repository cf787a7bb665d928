#include "layout.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace emaphm::diagnosis {

namespace {

double MedianStep(const SampleData& d) {
  std::vector<double> dt;
  const std::size_t n = std::min<std::size_t>(d.size(), 20001);
  dt.reserve(n);
  for (std::size_t k = 1; k < n; ++k) dt.push_back(d.t[k] - d.t[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

}  // namespace

Layout MakeLayout(const SampleData& d, const WindowOptions& w) {
  Layout l;
  l.dt = MedianStep(d);
  l.bin_samples = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(w.bin / l.dt)));
  const double bin_s = static_cast<double>(l.bin_samples) * l.dt;
  l.window_bins =
      std::max<std::size_t>(4, static_cast<std::size_t>(std::llround(w.length / bin_s)));
  l.step_bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(w.step / bin_s)));
  l.guard_samples = static_cast<std::size_t>(std::ceil(w.limit_guard / l.dt - 1e-9));
  l.residual_guard_samples =
      static_cast<std::size_t>(std::ceil(w.residual_limit_guard / l.dt - 1e-9));
  return l;
}

std::vector<Bin> LayoutBins(const SampleData& d, const Layout& l, const DiagnosisOptions& options) {
  std::vector<Bin> bins =
      MakeBins(d, 0, d.size(), l.bin_samples, l.guard_samples, l.residual_guard_samples);
  (void)MarkRippleAliasedBins(&bins, 1.0 / l.dt, options.extract.pole_pairs, l.bin_seconds(),
                              static_cast<double>(l.window_bins) * l.bin_seconds(),
                              options.window.ripple_harmonics);
  return bins;
}

}  // namespace emaphm::diagnosis
