#pragma once
// Rendering analysis results: JSON (schema in docs/design-model.md), readable terminal tables,
// and CSV. Also the Graphviz DOT export and the synthetic model generator.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

/// The results of one `design analyze` run; absent analyses were not requested.
struct DesignReport {
  std::optional<CriticalityResult> criticality;
  std::optional<ReliabilityResult> reliability;
  std::vector<ReachabilityResult> reachability;
  std::optional<DiagnosabilityResult> diagnosability;
  std::optional<CoverageResult> coverage;
  std::optional<TradeResult> trade;
};

[[nodiscard]] nlohmann::ordered_json ToJson(const CompiledModel& m, const DesignReport& r);
[[nodiscard]] std::string RenderTable(const CompiledModel& m, const DesignReport& r);
/// One CSV table per analysis; with several analyses, each table is preceded by a line
/// "# <analysis>" and separated by a blank line.
[[nodiscard]] std::string RenderCsv(const CompiledModel& m, const DesignReport& r);

enum class GraphView { kFunctional, kPropagation, kBoth };
/// Graphviz DOT: the functional model (blocks nested as clusters, typed connections) and/or
/// the failure propagation (modes -> symptoms/effects -> ..., with observing tests).
[[nodiscard]] std::string ToDot(const CompiledModel& m, GraphView view);

struct SynthOptions {
  int32_t failure_modes = 10000;
  int32_t blocks = 2000;
  int32_t sensors = 300;
  int32_t algorithms = 200;
  int64_t causal_links = 50000;
  uint64_t seed = 1;
  [[nodiscard]] bool IsValid(std::string* error) const;
};
/// A synthetic but well-formed model (deterministic in the seed): a block tree with LRUs and
/// connections, failure modes with exponential/Weibull lives, an acyclic mode -> mode layer,
/// symptoms and effects propagating along connections, sensors and algorithms over them.
[[nodiscard]] Model SynthesizeModel(const SynthOptions& options);

}  // namespace emaphm::design
