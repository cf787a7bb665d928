#include "emaphm/sim/parameters.h"

#include <cmath>

#include <fmt/format.h>

namespace emaphm::sim {

bool ParameterInfo::Accepts(double value) const {
  if (!std::isfinite(value)) return false;
  if (min_exclusive ? !(value > min) : !(value >= min)) return false;
  return value <= max;
}

std::string ParameterInfo::RangeText() const {
  return fmt::format("{}{:g}, {:g}]", min_exclusive ? "(" : "[", min, max);
}

}  // namespace emaphm::sim
