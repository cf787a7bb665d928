#pragma once
#include <chrono>

namespace emaphm::workflow {

/// Wall-clock seconds on the steady clock since `since`.
inline double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace emaphm::workflow
