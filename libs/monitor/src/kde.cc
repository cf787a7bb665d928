#include "emaphm/monitor/kde.h"

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::monitor {
namespace {
constexpr double kInvSqrt2Pi = 0.39894228040143267794;

double Percentile(const std::vector<double>& sorted, double p) {
  const double pos = p * double(sorted.size() - 1);
  const std::size_t i = std::size_t(std::floor(pos));
  const std::size_t j = std::min(sorted.size() - 1, i + 1);
  return sorted[i] + (pos - double(i)) * (sorted[j] - sorted[i]);
}
}  // namespace

GaussianKde::GaussianKde(std::vector<double> samples, double bandwidth) : x_(std::move(samples)) {
  EMAPHM_CHECK(x_.size() >= 2, "KDE needs at least 2 samples");
  std::sort(x_.begin(), x_.end());
  if (bandwidth > 0.0) {
    h_ = bandwidth;
  } else {
    const double n = double(x_.size());
    double mean = 0.0;
    for (double v : x_) mean += v;
    mean /= n;
    double ss = 0.0;
    for (double v : x_) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / (n - 1.0));
    const double iqr = Percentile(x_, 0.75) - Percentile(x_, 0.25);
    double spread = iqr > 0.0 ? std::min(sd, iqr / 1.34) : sd;
    if (!(spread > 0.0)) spread = std::max(1e-12, std::abs(mean) * 1e-6);
    h_ = 0.9 * spread * std::pow(n, -0.2);
  }
}

double GaussianKde::Pdf(double x) const {
  double s = 0.0;
  for (double v : x_) {
    const double u = (x - v) / h_;
    s += std::exp(-0.5 * u * u);
  }
  return s * kInvSqrt2Pi / (double(x_.size()) * h_);
}

double GaussianKde::Cdf(double x) const {
  double s = 0.0;
  for (double v : x_) s += 0.5 * std::erfc(-(x - v) / (h_ * std::sqrt(2.0)));
  return s / double(x_.size());
}

double GaussianKde::Quantile(double p) const {
  EMAPHM_CHECK(p > 0.0 && p < 1.0, "quantile probability must be in (0, 1)");
  double lo = x_.front() - 10.0 * h_, hi = x_.back() + 10.0 * h_;
  while (Cdf(lo) > p) lo -= 10.0 * h_;
  while (Cdf(hi) < p) hi += 10.0 * h_;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (Cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double KdeThreshold(const std::vector<double>& healthy, double confidence) {
  return GaussianKde(healthy).Quantile(confidence);
}

}  // namespace emaphm::monitor
