#pragma once
// Synthetic design models of a given size, for benchmarks and scale tests (`design synth`).

#include <cstdint>
#include <string>

#include "emaphm/design/model.h"

namespace emaphm::design {

struct SynthOptions {
  int32_t failure_modes = 10000;
  int32_t blocks = 2000;
  int32_t sensors = 300;
  int32_t algorithms = 200;
  int64_t causal_links = 50000;
  uint64_t seed = 1;

  /// The sizes `design synth` derives from the number of failure modes M: blocks M/5 (>= 2),
  /// sensors 0.03 M and algorithms 0.02 M (>= 1 each), 5 M causal links.
  static SynthOptions Scaled(int32_t failure_modes, uint64_t seed);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// A synthetic but well-formed model (deterministic in the seed): a block tree with LRUs and
/// connections, failure modes with exponential/Weibull lives, an acyclic mode -> mode layer,
/// symptoms and effects propagating along connections, sensors and algorithms over them.
[[nodiscard]] Model SynthesizeModel(const SynthOptions& options);

}  // namespace emaphm::design
