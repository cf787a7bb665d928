#include "emaphm/degradation/insulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace emaphm::degradation {

namespace {
bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}
}  // namespace

bool InsulationParams::IsValid(std::string* error) const {
  if (!(reference_life > 0.0) || !std::isfinite(reference_life)) {
    return Fail(error, fmt::format("reference_life must be > 0 s (got {})", reference_life));
  }
  if (!(reference_temperature > 0.0) || !std::isfinite(reference_temperature)) {
    return Fail(error, "reference_temperature must be > 0 K");
  }
  if (!(halving_interval > 0.0) || !std::isfinite(halving_interval)) {
    return Fail(error, "halving_interval must be > 0 K");
  }
  if (!(initiation_life > 0.0) || !std::isfinite(initiation_life)) {
    return Fail(error, "initiation_life must be > 0");
  }
  if (!(initial_short_fraction > 0.0 && initial_short_fraction < 1.0)) {
    return Fail(error, "initial_short_fraction must be in (0, 1)");
  }
  if (!(growth_rate >= 0.0) || !std::isfinite(growth_rate)) {
    return Fail(error, "growth_rate must be >= 0 1/s");
  }
  if (!(life_scatter >= 0.0 && life_scatter < 5.0) ||
      !(growth_scatter >= 0.0 && growth_scatter < 5.0)) {
    return Fail(error, "life_scatter and growth_scatter must be in [0, 5)");
  }
  if (!(rate_volatility >= 0.0) || !std::isfinite(rate_volatility)) {
    return Fail(error, "rate_volatility must be >= 0");
  }
  if (error != nullptr) error->clear();
  return true;
}

double ActivationTemperature(const InsulationParams& p) {
  const double t = p.reference_temperature;
  return std::log(2.0) * t * (t + p.halving_interval) / p.halving_interval;
}

double ThermalAcceleration(const InsulationParams& p, double temperature) {
  return std::exp(ActivationTemperature(p) * (1.0 / p.reference_temperature - 1.0 / temperature));
}

double InsulationLife(const InsulationParams& p, double temperature) {
  return p.reference_life / ThermalAcceleration(p, temperature);
}

InsulationRates InsulationDerivatives(const InsulationParams& p, const InsulationState& x,
                                      double af, double life_scale, double growth_scale) {
  InsulationRates r;
  r.consumed_life = life_scale * af / p.reference_life;
  r.shorted_fraction =
      x.shorted_fraction < 1.0 ? growth_scale * p.growth_rate * af * x.shorted_fraction : 0.0;
  return r;
}

void AdvanceInsulation(const InsulationParams& p, double af, double dt, double life_scale,
                       double growth_scale, InsulationState* x) {
  const double life_rate = life_scale * af / p.reference_life;
  const double growth = growth_scale * p.growth_rate * af;
  double grow_time = dt;
  if (x->shorted_fraction <= 0.0) {
    const double remaining = std::max(0.0, p.initiation_life - x->consumed_life);
    const double d_life = life_rate * dt;
    x->consumed_life += d_life;
    if (remaining > 0.0 && d_life < remaining) return;
    if (remaining > 0.0) grow_time = dt - remaining / life_rate;
    x->shorted_fraction = p.initial_short_fraction;
  } else {
    x->consumed_life += life_rate * dt;
  }
  x->shorted_fraction = std::min(1.0, x->shorted_fraction * std::exp(growth * grow_time));
}

double InsulationTimeToShort(const InsulationParams& p, const InsulationState& x, double af,
                             double life_scale, double growth_scale, double threshold) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (x.shorted_fraction > 0.0 && x.shorted_fraction >= threshold) return 0.0;
  if (threshold > 1.0) return kInf;
  const double life_rate = life_scale * af / p.reference_life;
  const double growth = growth_scale * p.growth_rate * af;
  double t = 0.0;
  double s = x.shorted_fraction;
  if (s <= 0.0) {
    if (!(life_rate > 0.0)) return kInf;
    t = std::max(0.0, p.initiation_life - x.consumed_life) / life_rate;
    s = p.initial_short_fraction;
    if (s >= threshold) return t;
  }
  if (!(growth > 0.0)) return kInf;
  return t + std::log(threshold / s) / growth;
}

}  // namespace emaphm::degradation
