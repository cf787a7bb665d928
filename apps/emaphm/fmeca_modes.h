#pragma once
// Looking a failure mode up by id in a compiled design model (for priors from the FMECA rates:
// validate cranfield --fmeca, fusion posterior).

#include <cstdint>
#include <string>

#include "emaphm/design/compiled_model.h"

namespace emaphm::cli {

/// Node index of failure mode `id`, or -1 when the model has none of that id.
[[nodiscard]] inline int32_t FindFailureMode(const design::CompiledModel& model,
                                             const std::string& id) {
  for (int32_t m = 0; m < model.num_modes; ++m) {
    if (model.node_id(m) == id) return m;
  }
  return -1;
}

}  // namespace emaphm::cli
