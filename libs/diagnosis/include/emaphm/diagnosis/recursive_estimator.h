#pragma once
// Recursive (sample-by-sample) estimator: weighted recursive least squares with exponential
// forgetting on the reduced model's equations, for on-board use.
//
// Unknowns theta = (kappa, d_tau_c, g, bias); d_tau_c is the Coulomb friction in excess of the
// calibrated value. Every signal is passed through the same first-order low-pass filter F
// (time constant tau_f), which leaves the linear-in-parameter equations intact:
//   torque:   J F(dw) + tau_c0 F(sgn) + b F(w) + F(tau_L) = kappa k_t F(i) - d_tau_c F(sgn)
//   power:    F(P) - P_0 = kappa (R(T) F(sum i^2) + k_t F(i w))
//   position: F(x_meas) = g F(s theta + x_0 - c F_load) + bias   (c the drivetrain compliance)
// Update per sample: P <- P / lambda, lambda = exp(-dt / T_forget); then for each equation
//   K = P phi / (sigma^2 + phi' P phi);  theta += K (y - phi' theta);  P -= K phi' P.
// Current-limited samples skip the torque and power updates; the torque update also needs
// |w| > min_speed (sgn is undefined at rest).

#include <array>

#include "emaphm/diagnosis/reduced_model.h"
#include "emaphm/diagnosis/window_estimator.h"

namespace emaphm::diagnosis {

struct RecursiveEstimatorOptions {
  double forgetting_time = 2.0;        ///< [s] T_forget
  double filter_time_constant = 0.01;  ///< [s] tau_f
  double min_speed = 5.0;              ///< [rad/s]
  double initial_sigma_kappa = 0.2;    ///< [1] prior standard deviations of theta
  double initial_sigma_coulomb = 0.5;  ///< [N m]
  double initial_sigma_gain = 0.05;    ///< [1]
  double initial_sigma_bias = 0.005;   ///< [m]
  /// Per-sample measurement sigma = noise_scale * residual scale (the scales are for 10-sample
  /// bin means, so sqrt(10) turns them back into per-sample noise).
  double noise_scale = 3.1623;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Index into RecursiveEstimator::theta().
enum RlsIndex : int { kRlsKappa = 0, kRlsCoulombExcess, kRlsGain, kRlsBias, kRlsNumParams };

class RecursiveEstimator {
 public:
  RecursiveEstimator(const ReducedModelParams& model, const ResidualScales& scales,
                     const RecursiveEstimatorOptions& options);

  /// Processes one sample k of `data` (k = 0, 1, ... in order). Allocation-free.
  void Update(const SampleData& data, std::size_t k);

  [[nodiscard]] const std::array<double, kRlsNumParams>& theta() const { return theta_; }
  /// Standard deviation of theta[i] (sqrt of the diagonal of P).
  [[nodiscard]] double Sigma(int i) const;
  [[nodiscard]] std::size_t samples() const { return samples_; }

 private:
  void Measure(const std::array<double, kRlsNumParams>& phi, double y, double sigma);

  ReducedModelParams model_;
  ResidualScales scales_;
  RecursiveEstimatorOptions options_;
  std::array<double, kRlsNumParams> theta_{};
  std::array<double, kRlsNumParams * kRlsNumParams> p_{};
  std::array<double, kRlsNumParams> p_max_{};
  // Filter states.
  double f_w_ = 0, f_dw_ = 0, f_sgn_ = 0, f_i_ = 0, f_i2_ = 0, f_iw_ = 0, f_p_ = 0, f_tl_ = 0,
         f_x_ = 0, f_xe_ = 0, f_temp_ = 0, prev_f_w_ = 0;
  std::size_t samples_ = 0;
};

}  // namespace emaphm::diagnosis
