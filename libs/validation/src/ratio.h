#pragma once
#include <cmath>

namespace emaphm::validation {

/// a / b, or NaN when b is not positive (a fraction of no cycles is not available).
inline double Ratio(int a, int b) { return b > 0 ? double(a) / double(b) : std::nan(""); }

}  // namespace emaphm::validation
