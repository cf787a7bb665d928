#pragma once
// Graphviz DOT export of a compiled design model (docs/design-model.md, "Graph").

#include <array>
#include <string>

#include "emaphm/design/compiled_model.h"

namespace emaphm::design {

enum class GraphView { kFunctional, kPropagation, kBoth };
constexpr auto EnumNames(GraphView) {
  return std::array{EnumEntry{GraphView::kFunctional, "functional"},
                    EnumEntry{GraphView::kPropagation, "propagation"},
                    EnumEntry{GraphView::kBoth, "both"}};
}

/// Graphviz DOT: the functional model (blocks nested as clusters, typed connections) and/or
/// the failure propagation (modes -> symptoms/effects -> ..., with observing tests).
[[nodiscard]] std::string ToDot(const CompiledModel& m, GraphView view);

}  // namespace emaphm::design
