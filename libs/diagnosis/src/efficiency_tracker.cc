#include "emaphm/diagnosis/efficiency_tracker.h"

#include <cmath>

namespace emaphm::diagnosis {

bool EfficiencyTrackerOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(time_constant >= 0.0)) return fail("efficiency tracking time_constant must be >= 0");
  if (!(min_speed >= 0.0)) return fail("efficiency tracking min_speed must be >= 0");
  if (!(min_load_spread > 0.0)) return fail("efficiency tracking min_load_spread must be > 0");
  if (!(min_bins >= 3.0)) return fail("efficiency tracking min_bins must be >= 3");
  if (correlation_bins < 0) return fail("efficiency tracking correlation_bins must be >= 0");
  if (!(max_kappa_deviation > 0.0))
    return fail("efficiency tracking max_kappa_deviation must be > 0");
  if (!(max_relative_sigma > 0.0))
    return fail("efficiency tracking max_relative_sigma must be > 0");
  if (!(max_friction_deviation > 0.0)) {
    return fail("efficiency tracking max_friction_deviation must be > 0");
  }
  return true;
}

EfficiencyTracker::EfficiencyTracker(const ReducedModelParams& model,
                                     const EfficiencyTrackerOptions& options)
    : model_(model), options_(options) {}

void EfficiencyTracker::Add(const Bin& b, double bin_seconds, const ModelState& latest) {
  const double kappa = latest.kappa, coulomb = latest.coulomb;
  if (!(options_.time_constant > 0.0)) return;
  if (std::abs(kappa - 1.0) > options_.max_kappa_deviation) return;
  if (std::abs(coulomb - model_.coulomb) >
      options_.max_friction_deviation * model_.TorqueCapacity()) {
    return;
  }
  const double decay = std::exp(-bin_seconds / options_.time_constant);
  for (Cell& c : cells_) {
    c.w *= decay;
    c.w2 *= decay * decay;
    c.x *= decay;
    c.y *= decay;
    c.xx *= decay;
    c.xy *= decay;
    c.yy *= decay;
  }
  if (!b.electrical_valid || !(std::abs(b.w) > options_.min_speed)) return;
  const bool driving = DrivingQuadrant(model_, b.force, b.w);
  Cell& c = cells_[(driving ? 2 : 0) + (b.w > 0.0 ? 1 : 0)];
  const double x = model_.Scale() * b.force;
  const double y = kappa * model_.torque_constant * b.i_eq - latest.inertia * b.dw -
                   latest.viscous * b.w -
                   coulomb * SmoothSign(b.w / model_.friction_smoothing_speed);
  c.w += 1.0;
  c.w2 += 1.0;
  c.x += x;
  c.y += y;
  c.xx += x * x;
  c.xy += x * y;
  c.yy += y * y;
}

bool EfficiencyTracker::Slope(const Cell& c, double* slope, double* var) const {
  if (!(c.w > 0.0) || !(c.w2 > 0.0)) return false;
  const double n_eff = c.w * c.w / c.w2;
  if (n_eff < options_.min_bins) return false;
  const double mx = c.x / c.w, my = c.y / c.w;
  const double sxx = c.xx / c.w - mx * mx;  // weighted variance of s F
  if (!(sxx > options_.min_load_spread * options_.min_load_spread)) return false;
  const double sxy = c.xy / c.w - mx * my;
  const double syy = c.yy / c.w - my * my;
  *slope = sxy / sxx;
  const double resid = std::max(syy - *slope * sxy, 0.0) * n_eff / (n_eff - 2.0);
  *var = resid / (sxx * n_eff) * (1.0 + 2.0 * options_.correlation_bins);
  return true;
}

EfficiencyEstimate EfficiencyTracker::Estimate() const {
  EfficiencyEstimate e;
  // Information-weighted slope of each quadrant from its two direction cells.
  double g[2] = {0.0, 0.0}, v[2] = {0.0, 0.0};
  for (int q = 0; q < 2; ++q) {
    double info = 0.0, sum = 0.0;
    for (int dir = 0; dir < 2; ++dir) {
      double s = 0.0, var = 0.0;
      if (Slope(cells_[2 * q + dir], &s, &var) && var > 0.0) {
        info += 1.0 / var;
        sum += s / var;
      }
    }
    if (!(info > 0.0)) return e;
    g[q] = sum / info;
    v[q] = 1.0 / info;
  }
  // g[0] back-driven slope eta_b / kappa, g[1] driving slope 1 / (eta_d kappa).
  if (!(g[0] > 0.0 && g[1] > 0.0) || !(model_.efficiency_back > 0.0)) return e;
  const double eta = g[0] / (g[1] * model_.efficiency_back);
  if (!(eta > 0.0 && eta <= 1.0)) return e;
  e.value = eta;
  e.sigma = eta * std::sqrt(v[0] / (g[0] * g[0]) + v[1] / (g[1] * g[1]));
  e.identified = e.sigma < options_.max_relative_sigma * eta;
  return e;
}

}  // namespace emaphm::diagnosis
