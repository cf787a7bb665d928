#pragma once
#include <algorithm>
#include <vector>

namespace emaphm::twin {

/// Whether run number x is in the list v.
inline bool Contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace emaphm::twin
