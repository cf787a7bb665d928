#pragma once
// Sample layout of a run for the window pipeline: the median sample step and the bin, window,
// hop and current-limit guard lengths in samples or bins (shared by Diagnose and Calibrate).

#include <cstddef>
#include <vector>

#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {

struct Layout {
  double dt = 0.0;  ///< [s] median sample step (of the first 20,001 samples)
  std::size_t bin_samples = 1, window_bins = 4, step_bins = 1, guard_samples = 0;
  std::size_t residual_guard_samples = 0;  ///< window.residual_limit_guard (Bin::near_limit)
  [[nodiscard]] double bin_seconds() const { return static_cast<double>(bin_samples) * dt; }
};

[[nodiscard]] Layout MakeLayout(const SampleData& d, const WindowOptions& w);

/// The run's bins (MakeBins over all samples), with the ripple-aliased ones marked when
/// options.window.ripple_harmonics > 0 (MarkRippleAliasedBins, p = options.extract.pole_pairs).
[[nodiscard]] std::vector<Bin> LayoutBins(const SampleData& d, const Layout& l,
                                          const DiagnosisOptions& options);

}  // namespace emaphm::diagnosis
