#include "emaphm/diagnosis/recursive_estimator.h"

#include <algorithm>
#include <cmath>

namespace emaphm::diagnosis {

bool RecursiveEstimatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(forgetting_time > 0.0)) return fail("forgetting_time must be > 0");
  if (!(filter_time_constant > 0.0)) return fail("filter_time_constant must be > 0");
  if (!(noise_scale > 0.0)) return fail("noise_scale must be > 0");
  if (!(min_speed >= 0.0)) return fail("min_speed must be >= 0");
  if (!(initial_sigma_kappa > 0.0 && initial_sigma_coulomb > 0.0 && initial_sigma_gain > 0.0 &&
        initial_sigma_bias > 0.0)) {
    return fail("initial sigmas must be > 0");
  }
  return true;
}

RecursiveEstimator::RecursiveEstimator(const ReducedModelParams& model,
                                       const ResidualScales& scales,
                                       const RecursiveEstimatorOptions& options)
    : model_(model), scales_(scales), options_(options) {
  theta_ = {1.0, 0.0, 1.0, 0.0};
  const double s0[kRlsNumParams] = {options.initial_sigma_kappa, options.initial_sigma_coulomb,
                                    options.initial_sigma_gain, options.initial_sigma_bias};
  p_.fill(0.0);
  for (int i = 0; i < kRlsNumParams; ++i) {
    p_[i * kRlsNumParams + i] = s0[i] * s0[i];
    p_max_[i] = s0[i] * s0[i];
  }
}

double RecursiveEstimator::Sigma(int i) const {
  return std::sqrt(std::max(p_[i * kRlsNumParams + i], 0.0));
}

void RecursiveEstimator::Measure(const std::array<double, kRlsNumParams>& phi, double y,
                                 double sigma) {
  constexpr int n = kRlsNumParams;
  double pphi[n];
  double denom = sigma * sigma;
  for (int i = 0; i < n; ++i) {
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += p_[i * n + j] * phi[j];
    pphi[i] = acc;
    denom += phi[i] * acc;
  }
  double pred = 0.0;
  for (int i = 0; i < n; ++i) pred += phi[i] * theta_[i];
  const double innov = y - pred;
  const double inv = 1.0 / denom;
  for (int i = 0; i < n; ++i) theta_[i] += pphi[i] * inv * innov;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) p_[i * n + j] -= pphi[i] * pphi[j] * inv;  // P symmetric
  }
}

void RecursiveEstimator::Update(const SampleData& d, std::size_t k) {
  const double dt = k > 0 ? d.t[k] - d.t[k - 1] : 0.0;
  const double w_raw = k > 0 ? (d.theta[k] - d.theta[k - 1]) / dt : 0.0;
  const double x_enc = model_.EncoderPosition(d.theta[k], d.force[k]);
  if (samples_ == 0) {
    f_w_ = prev_f_w_ = 0.0;
    f_i_ = d.i_eq[k];
    f_i2_ = d.sum_i2[k];
    f_p_ = d.power[k];
    f_x_ = d.x_meas[k];
    f_xe_ = x_enc;
    f_temp_ = d.temperature[k];
    f_tl_ = model_.Scale() * d.force[k];
    f_sgn_ = 0.0;
    f_iw_ = 0.0;
    f_dw_ = 0.0;
    ++samples_;
    return;
  }
  ++samples_;
  const double a = dt / (options_.filter_time_constant + dt);  // first-order filter gain
  auto filt = [a](double& state, double value) { state += a * (value - state); };
  prev_f_w_ = f_w_;
  filt(f_w_, w_raw);
  const double dw = (f_w_ - prev_f_w_) / dt;
  f_dw_ = dw;  // derivative of the filtered speed = filtered derivative
  filt(f_sgn_, SmoothSign(f_w_ / model_.friction_smoothing_speed));
  filt(f_i_, d.i_eq[k]);
  filt(f_i2_, d.sum_i2[k]);
  filt(f_iw_, d.i_eq[k] * w_raw);
  filt(f_p_, d.power[k]);
  filt(f_tl_, ReflectedLoadTorque(model_, d.force[k], f_w_));
  filt(f_x_, d.x_meas[k]);
  filt(f_xe_, x_enc);
  filt(f_temp_, d.temperature[k]);

  // Forgetting once per sample, with the covariance kept below its prior (no wind-up).
  const double lambda = std::exp(-dt / options_.forgetting_time);
  for (int i = 0; i < kRlsNumParams; ++i) {
    for (int j = 0; j < kRlsNumParams; ++j) p_[i * kRlsNumParams + j] /= lambda;
  }
  for (int i = 0; i < kRlsNumParams; ++i) {
    const double pii = p_[i * kRlsNumParams + i];
    if (pii > p_max_[i]) {
      const double s = std::sqrt(p_max_[i] / pii);
      for (int j = 0; j < kRlsNumParams; ++j) {
        p_[i * kRlsNumParams + j] *= s;
        p_[j * kRlsNumParams + i] *= s;
      }
    }
  }
  const bool limited = d.limited[k] != 0;
  if (!limited && std::abs(f_w_) > options_.min_speed) {
    const double y =
        model_.inertia * f_dw_ + model_.coulomb * f_sgn_ + model_.viscous * f_w_ + f_tl_;
    Measure({model_.torque_constant * f_i_, -f_sgn_, 0.0, 0.0}, y,
            options_.noise_scale * scales_.torque);
  }
  if (!limited) {
    const double r = model_.Resistance(f_temp_);
    Measure({r * f_i2_ + model_.torque_constant * f_iw_, 0.0, 0.0, 0.0},
            f_p_ - model_.bus_power_offset, options_.noise_scale * scales_.power);
  }
  Measure({0.0, 0.0, f_xe_, 1.0}, f_x_, options_.noise_scale * scales_.position);
}

}  // namespace emaphm::diagnosis
