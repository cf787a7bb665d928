#include "emaphm/sim/integrators.h"

#include <cmath>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::sim {

std::unique_ptr<Integrator> MakeCvodeIntegrator(const System& system,
                                                const IntegratorOptions& options);

bool IntegratorOptions::IsValid(std::string* error) const {
  if (!(rtol > 0.0 && rtol < 1.0)) {
    if (error) *error = "rtol must be in (0, 1)";
    return false;
  }
  if (!(atol > 0.0)) {
    if (error) *error = "atol must be positive";
    return false;
  }
  if (max_steps_per_interval < 1) {
    if (error) *error = "max_steps_per_interval must be >= 1";
    return false;
  }
  return true;
}

std::unique_ptr<Integrator> MakeIntegrator(const System& system, const IntegratorOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  switch (options.kind) {
    case IntegratorKind::kRk4:
      return std::make_unique<Rk4Integrator>(system);
    case IntegratorKind::kRk3:
      return std::make_unique<Rk3Integrator>(system);
    case IntegratorKind::kCvode:
      return MakeCvodeIntegrator(system, options);
  }
  EMAPHM_CHECK(false, "unknown integrator kind");
  return nullptr;
}

Rk4Integrator::Rk4Integrator(const System& system) : system_(system) {
  const auto n = static_cast<std::size_t>(system.num_continuous_states());
  k1_.assign(n, 0.0);
  k2_.assign(n, 0.0);
  k3_.assign(n, 0.0);
  k4_.assign(n, 0.0);
  tmp_.assign(n, 0.0);
}

bool Rk4Integrator::Advance(const Context& context, double t0, double t1, double* x) {
  const std::size_t n = k1_.size();
  const double h = t1 - t0;
  const double h2 = 0.5 * h;
  // Distinct buffers (the state, four stages, the stage argument): tell the compiler so the
  // stage loops vectorise without run-time overlap checks.
  double* __restrict__ k1 = k1_.data();
  double* __restrict__ k2 = k2_.data();
  double* __restrict__ k3 = k3_.data();
  double* __restrict__ k4 = k4_.data();
  double* __restrict__ tmp = tmp_.data();
  system_.CalcDerivativesUnchecked(context, t0, x, k1);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k1[i];
  system_.CalcDerivativesUnchecked(context, t0 + h2, tmp, k2);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k2[i];
  system_.CalcDerivativesUnchecked(context, t0 + h2, tmp, k3);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * k3[i];
  system_.CalcDerivativesUnchecked(context, t1, tmp, k4);
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) x[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
  evaluations_ += 4;
  return true;
}

Rk3Integrator::Rk3Integrator(const System& system) : system_(system) {
  const auto n = static_cast<std::size_t>(system.num_continuous_states());
  k1_.assign(n, 0.0);
  k2_.assign(n, 0.0);
  k3_.assign(n, 0.0);
  tmp_.assign(n, 0.0);
}

bool Rk3Integrator::Advance(const Context& context, double t0, double t1, double* x) {
  const std::size_t n = k1_.size();
  const double h = t1 - t0;
  const double h2 = 0.5 * h;
  double* __restrict__ k1 = k1_.data();
  double* __restrict__ k2 = k2_.data();
  double* __restrict__ k3 = k3_.data();
  double* __restrict__ tmp = tmp_.data();
  system_.CalcDerivativesUnchecked(context, t0, x, k1);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h2 * k1[i];
  system_.CalcDerivativesUnchecked(context, t0 + h2, tmp, k2);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = x[i] + h * (2.0 * k2[i] - k1[i]);
  system_.CalcDerivativesUnchecked(context, t1, tmp, k3);
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) x[i] += h6 * (k1[i] + 4.0 * k2[i] + k3[i]);
  evaluations_ += 3;
  return true;
}

}  // namespace emaphm::sim
