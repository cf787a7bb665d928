#pragma once
// Named non-finite values shared by the libraries: kNaN marks "not available" in numeric
// results (written as JSON null by core/json.h's JsonNumber), kInf an unbounded quantity.

#include <limits>

namespace emaphm {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace emaphm
