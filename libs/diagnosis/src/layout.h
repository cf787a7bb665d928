#pragma once
// Sample layout of a run for the window pipeline: the median sample step and the bin, window,
// hop and current-limit guard lengths in samples or bins (shared by Diagnose and Calibrate).

#include <cstddef>

#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {

struct Layout {
  double dt = 0.0;  ///< [s] median sample step (of the first 20,001 samples)
  std::size_t bin_samples = 1, window_bins = 4, step_bins = 1, guard_samples = 0;
  [[nodiscard]] double bin_seconds() const { return static_cast<double>(bin_samples) * dt; }
};

[[nodiscard]] Layout MakeLayout(const SampleData& d, const WindowOptions& w);

}  // namespace emaphm::diagnosis
