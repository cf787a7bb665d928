// Reachability: causes and consequences of a target (docs/design-model.md, "Reachability").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

bool ReachabilityOptions::IsValid(std::string* error) const {
  if (target.empty()) {
    *error = "reachability needs a target id (--target)";
    return false;
  }
  return true;
}

namespace {

void Bfs(const Csr& graph, const std::vector<int32_t>& seeds, std::vector<uint8_t>* mark,
         std::vector<int32_t>* out) {
  std::vector<int32_t> queue(seeds);
  for (int32_t s : seeds) (*mark)[s] = 1;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const int32_t u = queue[k];
    for (const int32_t* p = graph.begin(u); p != graph.end(u); ++p) {
      if (!(*mark)[*p]) {
        (*mark)[*p] = 1;
        queue.push_back(*p);
        out->push_back(*p);
      }
    }
  }
}

void Attach(const CompiledModel& m, const std::vector<int32_t>& nodes, ReachSet* set,
            bool include_nodes) {
  std::vector<uint8_t> test_seen(m.num_tests(), 0), task_seen(m.num_tasks, 0),
      block_seen(m.num_blocks(), 0);
  for (int32_t v : nodes) {
    if (include_nodes) {
      switch (m.kind(v)) {
        case NodeKind::kFailureMode:
          set->modes.push_back(v);
          break;
        case NodeKind::kSymptom:
          set->symptoms.push_back(v - m.num_modes);
          break;
        case NodeKind::kEffect:
          set->effects.push_back(v - m.num_modes - m.num_symptoms);
          break;
      }
    }
    const int32_t b = m.event_block[v];
    if (b >= 0) block_seen[b] = 1;
    for (const int32_t* p = m.node_tests.begin(v); p != m.node_tests.end(v); ++p) {
      test_seen[*p] = 1;
    }
    if (m.kind(v) == NodeKind::kFailureMode) {
      for (const int32_t* p = m.mode_tasks.begin(v); p != m.mode_tasks.end(v); ++p) {
        task_seen[*p] = 1;
      }
    }
  }
  // Algorithms that use a linked sensor are linked too.
  for (int32_t a = 0; a < m.num_algorithms; ++a) {
    for (const int32_t* p = m.algorithm_sensors.begin(a); p != m.algorithm_sensors.end(a); ++p) {
      if (test_seen[*p]) test_seen[m.num_sensors + a] = 1;
    }
  }
  for (int32_t t = 0; t < m.num_tests(); ++t) {
    if (!test_seen[t]) continue;
    if (t < m.num_sensors) {
      set->sensors.push_back(t);
    } else {
      set->algorithms.push_back(t - m.num_sensors);
    }
  }
  for (int32_t k = 0; k < m.num_tasks; ++k) {
    if (task_seen[k]) set->tasks.push_back(k);
  }
  for (int32_t b = 0; b < m.num_blocks(); ++b) {
    if (block_seen[b]) set->blocks.push_back(b);
  }
  std::sort(set->modes.begin(), set->modes.end());
  std::sort(set->symptoms.begin(), set->symptoms.end());
  std::sort(set->effects.begin(), set->effects.end());
}

/// The causal nodes of a target: itself, or for a block every node on it or inside it.
std::vector<int32_t> TargetNodes(const CompiledModel& model, EntityRef target) {
  std::vector<int32_t> seeds;
  switch (target.kind) {
    case EntityKind::kFailureMode:
      seeds.push_back(target.index);
      break;
    case EntityKind::kSymptom:
      seeds.push_back(model.symptom_node(target.index));
      break;
    case EntityKind::kEffect:
      seeds.push_back(model.effect_node(target.index));
      break;
    default: {  // a block
      std::vector<uint8_t> inside(model.num_blocks(), 0);
      std::vector<int32_t> q{target.index};
      inside[target.index] = 1;
      for (std::size_t k = 0; k < q.size(); ++k) {
        for (const int32_t* p = model.block_children.begin(q[k]);
             p != model.block_children.end(q[k]); ++p) {
          inside[*p] = 1;
          q.push_back(*p);
        }
      }
      for (int32_t v = 0; v < model.num_nodes(); ++v) {
        if (model.event_block[v] >= 0 && inside[model.event_block[v]]) seeds.push_back(v);
      }
    }
  }
  return seeds;
}

/// The symptoms and effects of upstream modes are upstream evidence (diagnostic opportunities
/// for the causes) unless they are also consequences of the target.
void AddUpstreamEvidence(const CompiledModel& model, const std::vector<uint8_t>& mark_down,
                         std::vector<uint8_t>* mark_up, std::vector<int32_t>* up) {
  const std::size_t n_up = up->size();
  for (std::size_t k = 0; k < n_up; ++k) {
    if (model.kind((*up)[k]) != NodeKind::kFailureMode) continue;
    std::vector<int32_t> queue{(*up)[k]};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      for (const int32_t* p = model.causal_out.begin(queue[q]); p != model.causal_out.end(queue[q]);
           ++p) {
        if (*p < model.num_modes || (*mark_up)[*p] || mark_down[*p]) continue;
        (*mark_up)[*p] = 1;
        up->push_back(*p);
        queue.push_back(*p);
      }
    }
  }
}

}  // namespace

ReachabilityResult AnalyzeReachability(const CompiledModel& model,
                                       const ReachabilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  ReachabilityResult r;
  r.target = options.target;
  const std::optional<EntityRef> target = model.Find(options.target);
  if (!target) {
    throw InputError(
        SourceMark{}, "--target",
        fmt::format("no block, failure mode, symptom or effect '{}' in the model", options.target));
  }
  r.target_kind = target->kind;
  if (target->kind != EntityKind::kFailureMode && target->kind != EntityKind::kSymptom &&
      target->kind != EntityKind::kEffect && target->kind != EntityKind::kBlock) {
    throw InputError(SourceMark{}, "--target",
                     fmt::format("'{}' is a {}; reachability targets are blocks, failure modes, "
                                 "symptoms or effects",
                                 options.target, EnumName(target->kind)));
  }
  const std::vector<int32_t> seeds = TargetNodes(model, *target);
  const int32_t nv = model.num_nodes();
  std::vector<uint8_t> mark_down(nv, 0), mark_up(nv, 0);
  std::vector<int32_t> down, up;
  Bfs(model.causal_out, seeds, &mark_down, &down);
  Bfs(model.causal_in, seeds, &mark_up, &up);
  AddUpstreamEvidence(model, mark_down, &mark_up, &up);
  Attach(model, seeds, &r.at_target, true);
  Attach(model, up, &r.upstream, true);
  Attach(model, down, &r.downstream, true);
  return r;
}

}  // namespace emaphm::design
