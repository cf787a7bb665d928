#pragma once
// Small statistics shared by the scoring code (campaign summaries, diagnosis evaluation, reports):
//   Wilson interval   (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), z = 1.959964
//   Poisson bound     the exact (Garwood) one-sided upper bound on a Poisson mean after k events,
//                     the lambda with P(X <= k | lambda) = 1 - confidence (k = 0, 95 %:
//                     -ln 0.05 = 2.9957; in general chi2_confidence(2k + 2) / 2)
//   Quantile          linear interpolation between order statistics, position q (n - 1)

#include <array>
#include <cstdint>
#include <vector>

namespace emaphm {

/// 95 % Wilson score interval of k successes in n trials ({0, 1} for n = 0).
[[nodiscard]] std::array<double, 2> WilsonInterval(int64_t k, int64_t n);
/// Exact one-sided upper confidence bound on a Poisson mean after observing k >= 0 events,
/// confidence in (0, 1).
[[nodiscard]] double PoissonUpperBound(int64_t k, double confidence);
/// Quantile q in [0, 1] by linear interpolation between order statistics (NaN if empty).
[[nodiscard]] double Quantile(std::vector<double> values, double q);

}  // namespace emaphm
