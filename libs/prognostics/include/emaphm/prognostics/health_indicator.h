#pragma once
// A health indicator for a progression seen at discrete stages (the Cranfield spalling stages
// 1-8), fitted on plain feature vectors, and its monotonicity on cycles it was not fitted on.
//
// Fit (ridge regression of the stage on standardised features):
//   z_j = (x_j - mean_j) / sd_j          (training mean and sd; features with sd = 0 dropped)
//   w   = (Z^T Z + lambda n I)^-1 Z^T (s - mean_s),   HI(x) = mean_s + w . z(x)
// so HI is on the scale of the stage. lambda (ridge) trades fit for robustness to the many
// correlated features; it is a fixed option, not tuned on the evaluation runs.
// Monotonicity: Spearman's rho between the stage and HI over the unseen cycles, and over the
// per-stage medians of HI. This validates progression tracking, not remaining useful life: the
// stages are seeded defects with no time axis.

#include <span>
#include <string>
#include <vector>

namespace emaphm::prognostics {

struct HealthIndicatorOptions {
  double ridge = 1.0;  ///< [1] lambda, relative to the number of training rows
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct HealthIndicator {
  std::vector<int> used;       ///< indices of the features used (sd > 0 in training)
  std::vector<double> mean;    ///< per used feature
  std::vector<double> scale;   ///< 1 / sd per used feature
  std::vector<double> weight;  ///< w per used feature
  double offset = 0.0;         ///< mean_s

  /// HI of one feature vector (the full vector, as in training).
  [[nodiscard]] double Evaluate(std::span<const double> features) const;
};

/// Fits the indicator; rows of `features` are cycles. Throws InputError when there are fewer
/// than two rows, the rows differ in length, or a value is not finite.
[[nodiscard]] HealthIndicator FitHealthIndicator(const std::vector<std::vector<double>>& features,
                                                 std::span<const double> stages,
                                                 const HealthIndicatorOptions& options = {});

/// Chooses the ridge among `ridges` by leave-one-group-out cross-validation on the training
/// rows (the mean over held-out groups of Spearman's rho between stage and HI; `groups` are,
/// e.g., the test runs), then fits on all rows with it. The chosen value is in `*chosen`.
[[nodiscard]] HealthIndicator FitHealthIndicatorCrossValidated(
    const std::vector<std::vector<double>>& features, std::span<const double> stages,
    std::span<const int> groups, std::span<const double> ridges, double* chosen);

struct MonotonicityReport {
  int cycles = 0;
  double rho_cycles = 0.0;         ///< Spearman (stage, HI) over the cycles
  double rho_stage_medians = 0.0;  ///< Spearman (stage, median HI per stage)
  std::vector<double> stages;      ///< distinct stages, ascending
  std::vector<double> median;      ///< median HI per stage
};

/// Monotonicity of HI values against their stages.
[[nodiscard]] MonotonicityReport Monotonicity(std::span<const double> stages,
                                              std::span<const double> hi);

}  // namespace emaphm::prognostics
