#pragma once
// One-dimensional Gaussian kernel density estimate, used to set detection thresholds from
// healthy statistics:  f(x) = 1/(n h) sum_i phi((x - x_i)/h),  F(x) = 1/n sum_i Phi((x - x_i)/h).
// Default bandwidth: Silverman's rule h = 0.9 min(s, IQR/1.34) n^(-1/5).

#include <vector>

namespace emaphm::monitor {

class GaussianKde {
 public:
  /// `bandwidth` <= 0 selects Silverman's rule. Needs at least 2 samples.
  explicit GaussianKde(std::vector<double> samples, double bandwidth = 0.0);
  [[nodiscard]] double Pdf(double x) const;
  [[nodiscard]] double Cdf(double x) const;
  /// x with Cdf(x) = p, p in (0, 1), by bisection to a relative tolerance of 1e-12.
  [[nodiscard]] double Quantile(double p) const;
  [[nodiscard]] double bandwidth() const { return h_; }

 private:
  std::vector<double> x_;
  double h_ = 0.0;
};

/// Detection threshold: the `confidence` quantile of the KDE of healthy statistics, so that
/// the expected false-alarm rate is 1 - confidence.
[[nodiscard]] double KdeThreshold(const std::vector<double>& healthy, double confidence);

}  // namespace emaphm::monitor
