#include "emaphm/degradation/usage.h"

#include <fmt/format.h>

#include <cmath>

namespace emaphm::degradation {

bool Usage::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (segments.empty()) return fail("usage needs at least one duty segment");
  double sum = 0.0;
  for (const auto& s : segments) {
    if (!(s.fraction >= 0.0 && s.fraction <= 1.0)) {
      return fail(
          fmt::format("segment '{}': fraction must be in [0, 1] (got {})", s.name, s.fraction));
    }
    if (!(s.point.winding_temperature > 0.0) || !std::isfinite(s.point.winding_temperature)) {
      return fail(fmt::format("segment '{}': winding_temperature must be > 0 K", s.name));
    }
    if (!std::isfinite(s.point.ram_force) || !std::isfinite(s.point.ram_speed)) {
      return fail(fmt::format("segment '{}': ram_force and ram_speed must be finite", s.name));
    }
    sum += s.fraction;
  }
  if (!(mission_duration >= 0.0) || !std::isfinite(mission_duration)) {
    return fail("mission_duration must be >= 0 s");
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    return fail(fmt::format("duty fractions must sum to 1 (got {})", sum));
  }
  if (error != nullptr) error->clear();
  return true;
}

}  // namespace emaphm::degradation
