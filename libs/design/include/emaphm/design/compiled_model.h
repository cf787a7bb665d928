#pragma once
// The design model compiled once into an indexed graph: every entity gets an integer index
// (entities sorted by id, so the input order of a file never matters), references are resolved,
// and the links are stored as CSR adjacency. Analyses are free functions over a
// `const CompiledModel&` (see analyses.h); nothing here changes after Compile().
//
// Causal graph nodes ("events"): [0, M) failure modes, [M, M+S) symptoms, [M+S, M+S+E) effects.
// Edges: mode -> mode (causes), mode -> symptom/effect, symptom/effect -> symptom/effect.
// Tests: [0, NS) sensors, [NS, NS+NA) algorithms.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "emaphm/design/model.h"

namespace emaphm::design {

/// Compressed sparse rows: the neighbours of row r are cols[offsets[r] .. offsets[r+1]).
struct Csr {
  std::vector<int32_t> offsets{0};
  std::vector<int32_t> cols;

  [[nodiscard]] int32_t rows() const { return static_cast<int32_t>(offsets.size()) - 1; }
  [[nodiscard]] const int32_t* begin(int32_t r) const { return cols.data() + offsets[r]; }
  [[nodiscard]] const int32_t* end(int32_t r) const { return cols.data() + offsets[r + 1]; }
  [[nodiscard]] int32_t degree(int32_t r) const { return offsets[r + 1] - offsets[r]; }
  /// Builds from (row, col) pairs; duplicates are removed and each row's columns sorted.
  static Csr FromPairs(int32_t rows, std::vector<std::pair<int32_t, int32_t>> pairs);
  [[nodiscard]] Csr Transposed(int32_t cols_count) const;
};

/// The kinds of causal graph node.
enum class NodeKind { kFailureMode, kSymptom, kEffect };
constexpr auto EnumNames(NodeKind) {
  return std::array{EnumEntry{NodeKind::kFailureMode, "failure_mode"},
                    EnumEntry{NodeKind::kSymptom, "symptom"},
                    EnumEntry{NodeKind::kEffect, "effect"}};
}

/// Every kind of entity with an id (ids are unique across all of them).
enum class EntityKind { kBlock, kFailureMode, kSymptom, kEffect, kSensor, kAlgorithm, kTask };
constexpr auto EnumNames(EntityKind) {
  using K = EntityKind;
  return std::array{EnumEntry{K::kBlock, "block"},     EnumEntry{K::kFailureMode, "failure_mode"},
                    EnumEntry{K::kSymptom, "symptom"}, EnumEntry{K::kEffect, "effect"},
                    EnumEntry{K::kSensor, "sensor"},   EnumEntry{K::kAlgorithm, "algorithm"},
                    EnumEntry{K::kTask, "maintenance"}};
}

/// An entity found by id: its kind and its index among the entities of that kind.
struct EntityRef {
  EntityKind kind = EntityKind::kBlock;
  int32_t index = -1;
};

struct CompiledModel {
  Model model;  ///< the source model, entity vectors sorted by id

  int32_t num_modes = 0, num_symptoms = 0, num_effects = 0;
  int32_t num_sensors = 0, num_algorithms = 0;
  [[nodiscard]] int32_t num_nodes() const { return num_modes + num_symptoms + num_effects; }
  [[nodiscard]] int32_t num_tests() const { return num_sensors + num_algorithms; }
  [[nodiscard]] int32_t num_blocks() const { return static_cast<int32_t>(model.blocks.size()); }

  [[nodiscard]] NodeKind kind(int32_t node) const {
    return node < num_modes                  ? NodeKind::kFailureMode
           : node < num_modes + num_symptoms ? NodeKind::kSymptom
                                             : NodeKind::kEffect;
  }
  [[nodiscard]] const std::string& node_id(int32_t node) const;
  [[nodiscard]] const std::string& test_id(int32_t test) const;
  /// Id of block b, or "" for -1 (no block).
  [[nodiscard]] const std::string& block_id(int32_t b) const;
  [[nodiscard]] int32_t symptom_node(int32_t i) const { return num_modes + i; }
  [[nodiscard]] int32_t effect_node(int32_t i) const { return num_modes + num_symptoms + i; }

  // Blocks.
  std::vector<int32_t> block_parent;  ///< -1 for a root
  std::vector<int32_t> block_lru;     ///< nearest ancestor-or-self LRU (itself if none)
  Csr block_children;
  Csr connections_out;  ///< block -> blocks it feeds

  // Failure modes (index = node id).
  std::vector<int32_t> mode_block;
  std::vector<double> mode_rate;       ///< alpha * lambda_p per 10^6 h (Weibull: equivalent)
  std::vector<double> mode_weight;     ///< mode_rate / sum(mode_rate): rate weighting
  std::vector<uint8_t> mode_critical;  ///< safety- or flight-critical
  std::vector<int32_t> mode_topo;      ///< modes in topological order of mode -> mode causes
  std::vector<int32_t> event_block;    ///< block of each symptom/effect node, -1 if none

  // Causal graph over all nodes, and mode -> mode sub-graph.
  Csr causal_out, causal_in;
  Csr mode_children, mode_parents;

  // Tests.
  std::vector<uint8_t> test_is_sensor;
  std::vector<double> test_pd;  ///< detection probability (sensors: 1)
  std::vector<double> test_pfa;  ///< false-alarm probability in the operating time (sensors: 0)
  std::vector<double> test_cost, test_weight_kg;
  std::vector<uint8_t> test_baseline;
  std::vector<uint8_t> test_prognostic;
  std::vector<double> test_lead_time_h;
  Csr algorithm_sensors;  ///< algorithm index (0-based among algorithms) -> sensor indices
  Csr node_tests;         ///< node -> tests firing directly on it
  Csr test_nodes;         ///< test -> nodes it fires on directly

  // Maintenance.
  Csr task_modes;  ///< task -> failure modes it addresses (directly or through its LRUs)
  Csr mode_tasks;
  int32_t num_tasks = 0;

  /// Finds any entity by id (binary search in each kind's sorted list).
  [[nodiscard]] std::optional<EntityRef> Find(const std::string& id) const;
};

/// Resolves and checks the model: duplicate ids (across all entity kinds), dangling references,
/// references of the wrong kind, cycles in the block hierarchy and in mode -> mode causes,
/// effects propagating between blocks that no connection joins. Every problem found is added to
/// `problems` (the function does not stop at the first). Returns a usable model only if
/// problems->ok().
[[nodiscard]] CompiledModel Compile(Model model, Problems* problems);

/// Loads and compiles, throwing the first InputError if there is any problem.
[[nodiscard]] CompiledModel LoadAndCompile(const std::string& path);
[[nodiscard]] CompiledModel CompileOrThrow(Model model);

/// Every problem of a model file (`design check`): loading, then compiling even when loading
/// found problems (so dangling references are reported in the same run), sorted in file order
/// (the root file first, then by line and column).
struct ModelCheck {
  CompiledModel model;  ///< usable only if problems.ok()
  Problems problems;
};
[[nodiscard]] ModelCheck CheckModelFile(const std::string& path);

}  // namespace emaphm::design
