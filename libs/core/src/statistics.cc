#include "emaphm/core/statistics.h"

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"
#include "emaphm/core/numbers.h"

namespace emaphm {

namespace {

constexpr double kZ95 = 1.959963984540054;

// P(X <= k) for X ~ Poisson(lambda), each term in log space (no underflow of exp(-lambda)).
double PoissonCdf(int64_t k, double lambda) {
  if (lambda <= 0.0) return 1.0;
  double sum = 0.0;
  for (int64_t i = 0; i <= k; ++i) {
    const double x = static_cast<double>(i);
    sum += std::exp(x * std::log(lambda) - lambda - std::lgamma(x + 1.0));
  }
  return sum;
}

}  // namespace

std::array<double, 2> WilsonInterval(int64_t k, int64_t n) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = kZ95 * kZ95;
  const double denom = 1.0 + z2 / nn;
  const double center = (p + z2 / (2.0 * nn)) / denom;
  const double half = kZ95 * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

double PoissonUpperBound(int64_t k, double confidence) {
  EMAPHM_CHECK(k >= 0 && confidence > 0.0 && confidence < 1.0, "PoissonUpperBound: bad arguments");
  const double alpha = 1.0 - confidence;
  const double kk = static_cast<double>(k);
  double lo = 0.0, hi = kk + 20.0 * std::sqrt(kk + 1.0) + 20.0;
  for (int it = 0; it < 200; ++it) {  // the CDF decreases in lambda
    const double mid = 0.5 * (lo + hi);
    (PoissonCdf(k, mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + frac * (v[i + 1] - v[i]) : v[i];
}

}  // namespace emaphm
