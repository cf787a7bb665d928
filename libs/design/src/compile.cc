// Compile(): resolve ids, check the model, build the CSR graphs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "emaphm/core/yaml.h"
#include "emaphm/design/compiled_model.h"

namespace emaphm::design {

namespace {

using Kind = EntityKind;

struct Entry {
  Kind kind;
  int32_t index;
  SourceMark mark;
};

template <typename T>
void SortById(std::vector<T>* v) {
  std::stable_sort(v->begin(), v->end(), [](const T& a, const T& b) { return a.id < b.id; });
}

class Compiler {
 public:
  Compiler(CompiledModel* cm, Problems* problems) : cm_(cm), p_(problems) {}

  void Run() {
    Model& m = cm_->model;
    SortById(&m.blocks);
    SortById(&m.failure_modes);
    SortById(&m.symptoms);
    SortById(&m.effects);
    SortById(&m.sensors);
    SortById(&m.algorithms);
    SortById(&m.maintenance);
    std::stable_sort(
        m.connections.begin(), m.connections.end(), [](const Connection& a, const Connection& b) {
          return std::tie(a.from.id, a.to.id, a.type) < std::tie(b.from.id, b.to.id, b.type);
        });
    cm_->num_modes = static_cast<int32_t>(m.failure_modes.size());
    cm_->num_symptoms = static_cast<int32_t>(m.symptoms.size());
    cm_->num_effects = static_cast<int32_t>(m.effects.size());
    cm_->num_sensors = static_cast<int32_t>(m.sensors.size());
    cm_->num_algorithms = static_cast<int32_t>(m.algorithms.size());
    cm_->num_tasks = static_cast<int32_t>(m.maintenance.size());

    Register(m.blocks, Kind::kBlock);
    Register(m.failure_modes, Kind::kFailureMode);
    Register(m.symptoms, Kind::kSymptom);
    Register(m.effects, Kind::kEffect);
    Register(m.sensors, Kind::kSensor);
    Register(m.algorithms, Kind::kAlgorithm);
    Register(m.maintenance, Kind::kTask);

    Blocks();
    Modes();
    Events();
    Tests();
    Tasks();
    CheckSettings();
  }

 private:
  template <typename T>
  void Register(const std::vector<T>& list, Kind kind) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const T& e = list[i];
      auto [it, inserted] = ids_.emplace(e.id, Entry{kind, static_cast<int32_t>(i), e.mark});
      if (!inserted) {
        p_->errors.emplace_back(e.mark, e.key + ".id",
                                fmt::format("duplicate id '{}' (already defined as {} at {})", e.id,
                                            EnumName(it->second.kind), it->second.mark.ToString()));
      }
    }
  }

  /// Index of `ref` if it names one of `kinds`, else records an error and returns -1.
  std::pair<Kind, int32_t> Resolve(const Ref& ref, std::initializer_list<Kind> kinds,
                                   const char* what) {
    auto it = ids_.find(ref.id);
    if (it == ids_.end()) {
      const auto& invalid = cm_->model.invalid_ids;
      if (std::find(invalid.begin(), invalid.end(), ref.id) != invalid.end()) {
        return {Kind::kBlock, -1};  // its definition was already reported as bad
      }
      std::vector<std::string> candidates;
      for (const auto& [id, entry] : ids_) {
        if (std::find(kinds.begin(), kinds.end(), entry.kind) != kinds.end()) {
          candidates.push_back(id);
        }
      }
      std::sort(candidates.begin(), candidates.end());
      std::string msg = fmt::format("unknown {} '{}'", what, ref.id);
      if (candidates.size() < 5000) {
        const std::string near = yaml::ClosestMatch(ref.id, candidates);
        if (!near.empty()) msg += fmt::format(" (did you mean '{}'?)", near);
      }
      p_->errors.emplace_back(ref.mark, ref.key, msg);
      return {Kind::kBlock, -1};
    }
    if (std::find(kinds.begin(), kinds.end(), it->second.kind) == kinds.end()) {
      p_->errors.emplace_back(
          ref.mark, ref.key,
          fmt::format("'{}' is a {}, expected a {}", ref.id, EnumName(it->second.kind), what));
      return {Kind::kBlock, -1};
    }
    return {it->second.kind, it->second.index};
  }

  int32_t EventNode(std::pair<Kind, int32_t> r) const {
    if (r.second < 0) return -1;
    switch (r.first) {
      case Kind::kFailureMode:
        return r.second;
      case Kind::kSymptom:
        return cm_->symptom_node(r.second);
      case Kind::kEffect:
        return cm_->effect_node(r.second);
      default:
        return -1;
    }
  }

  void Blocks() {
    const Model& m = cm_->model;
    const int32_t nb = cm_->num_blocks();
    cm_->block_parent.assign(nb, -1);
    for (int32_t b = 0; b < nb; ++b) {
      if (m.blocks[b].parent) {
        cm_->block_parent[b] = Resolve(*m.blocks[b].parent, {Kind::kBlock}, "block").second;
      }
    }
    // Hierarchy cycles: follow parents with a colouring walk.
    std::vector<int8_t> state(nb, 0);  // 0 new, 1 on the current walk, 2 done
    for (int32_t b = 0; b < nb; ++b) {
      std::vector<int32_t> walk;
      int32_t x = b;
      while (x >= 0 && state[x] == 0) {
        state[x] = 1;
        walk.push_back(x);
        x = cm_->block_parent[x];
      }
      if (x >= 0 && state[x] == 1) {
        std::vector<std::string> names;
        auto start = std::find(walk.begin(), walk.end(), x);
        for (auto it = start; it != walk.end(); ++it) names.push_back(m.blocks[*it].id);
        names.push_back(m.blocks[x].id);
        const Block& bx = m.blocks[x];
        p_->errors.emplace_back(
            bx.parent ? bx.parent->mark : bx.mark, bx.parent ? bx.parent->key : bx.key,
            fmt::format("cycle in the block hierarchy: {}", fmt::join(names, " -> parent ")));
        for (auto it = start; it != walk.end(); ++it) cm_->block_parent[*it] = -1;
      }
      for (int32_t w : walk) state[w] = 2;
    }
    std::vector<std::pair<int32_t, int32_t>> child_pairs;
    for (int32_t b = 0; b < nb; ++b) {
      if (cm_->block_parent[b] >= 0) child_pairs.emplace_back(cm_->block_parent[b], b);
    }
    cm_->block_children = Csr::FromPairs(nb, std::move(child_pairs));
    cm_->block_lru.assign(nb, -1);
    for (int32_t b = 0; b < nb; ++b) {
      int32_t x = b;
      while (x >= 0 && !m.blocks[x].lru) x = cm_->block_parent[x];
      cm_->block_lru[b] = x >= 0 ? x : b;
    }
    std::vector<std::pair<int32_t, int32_t>> conn;
    for (const Connection& c : m.connections) {
      const int32_t f = Resolve(c.from, {Kind::kBlock}, "block").second;
      const int32_t t = Resolve(c.to, {Kind::kBlock}, "block").second;
      if (f >= 0 && t >= 0) {
        if (f == t) {
          p_->errors.emplace_back(c.to.mark, c.to.key, "a connection must join two blocks");
        } else {
          conn.emplace_back(f, t);
          // A connection between two blocks also joins their ancestors (a wire from the drive's
          // switches to the motor's windings connects the drive and the motor).
          for (int32_t x = f; x >= 0; x = cm_->block_parent[x]) {
            for (int32_t y = t; y >= 0; y = cm_->block_parent[y]) {
              if (x != y) connected_.insert(PairKey(x, y));
            }
          }
        }
      }
    }
    cm_->connections_out = Csr::FromPairs(nb, std::move(conn));
  }

  static uint64_t PairKey(int32_t a, int32_t b) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
  }

  bool IsAncestorOrSelf(int32_t a, int32_t b) const {  // a is b or an ancestor of b
    for (int32_t x = b; x >= 0; x = cm_->block_parent[x]) {
      if (x == a) return true;
    }
    return false;
  }

  /// True if an effect may propagate from block a to block b: same block, one contains the
  /// other, or a connection runs from a's subtree or ancestors to b's subtree or ancestors.
  bool MayPropagate(int32_t a, int32_t b) const {
    if (a < 0 || b < 0 || a == b) return true;
    if (IsAncestorOrSelf(a, b) || IsAncestorOrSelf(b, a)) return true;
    for (int32_t x = a; x >= 0; x = cm_->block_parent[x]) {
      for (int32_t y = b; y >= 0; y = cm_->block_parent[y]) {
        if (connected_.count(PairKey(x, y))) return true;
      }
    }
    return false;
  }

  void Modes() {
    Model& m = cm_->model;
    const int32_t nm = cm_->num_modes;
    cm_->mode_block.assign(nm, -1);
    cm_->mode_rate.assign(nm, 0.0);
    cm_->mode_critical.assign(nm, 0);
    const double t_ref = m.settings.reference_time_h;
    for (int32_t i = 0; i < nm; ++i) {
      const FailureMode& f = m.failure_modes[i];
      cm_->mode_block[i] = Resolve(f.block, {Kind::kBlock}, "block").second;
      // Exponential: alpha * lambda_p exactly; Weibull: the mean rate over T, 1e6 H(T) / T.
      cm_->mode_rate[i] =
          f.life.weibull
              ? 1e6 * f.mode_ratio * std::pow(t_ref / f.life.scale_h, f.life.shape) / t_ref
              : f.mode_ratio * f.life.rate_per_mh;
      cm_->mode_critical[i] = (f.safety_critical || f.flight_critical) ? 1 : 0;
      for (const Ref& c : f.causes) {
        const int32_t j = Resolve(c, {Kind::kFailureMode}, "failure mode").second;
        if (j == i) {
          p_->errors.emplace_back(c.mark, c.key, "a failure mode cannot cause itself");
        } else if (j >= 0) {
          mode_pairs_.emplace_back(i, j);
          causal_.emplace_back(i, j);
        }
      }
      for (const Ref& s : f.symptoms) {
        const int32_t node =
            EventNode(Resolve(s, {Kind::kSymptom, Kind::kEffect}, "symptom or effect"));
        if (node >= 0) causal_.emplace_back(i, node);
      }
      if (f.symptoms.empty() && f.causes.empty()) {
        p_->warnings.emplace_back(f.mark, f.key,
                                  fmt::format("failure mode '{}' has no symptoms and causes "
                                              "nothing: no test can ever detect it",
                                              f.id));
      }
    }
    const double total = std::accumulate(cm_->mode_rate.begin(), cm_->mode_rate.end(), 0.0);
    cm_->mode_weight.resize(nm);
    for (int32_t i = 0; i < nm; ++i) {
      cm_->mode_weight[i] = total > 0 ? cm_->mode_rate[i] / total : 0.0;
    }
    cm_->mode_children = Csr::FromPairs(nm, mode_pairs_);
    cm_->mode_parents = cm_->mode_children.Transposed(nm);
    // Topological order (Kahn); leftover modes sit on or behind a cycle.
    std::vector<int32_t> indeg(nm, 0);
    for (int32_t i = 0; i < nm; ++i) indeg[i] = cm_->mode_parents.degree(i);
    std::vector<int32_t> order;
    order.reserve(nm);
    for (int32_t i = 0; i < nm; ++i) {
      if (indeg[i] == 0) order.push_back(i);
    }
    for (std::size_t k = 0; k < order.size(); ++k) {
      const int32_t u = order[k];
      for (const int32_t* p = cm_->mode_children.begin(u); p != cm_->mode_children.end(u); ++p) {
        if (--indeg[*p] == 0) order.push_back(*p);
      }
    }
    if (static_cast<int32_t>(order.size()) != nm) ReportModeCycle(indeg);
    cm_->mode_topo = std::move(order);
  }

  void ReportModeCycle(const std::vector<int32_t>& indeg) {
    const Model& m = cm_->model;
    // Walk backwards along parents that are still unresolved until a mode repeats.
    int32_t start = -1;
    for (int32_t i = 0; i < cm_->num_modes; ++i) {
      if (indeg[i] > 0) {
        start = i;
        break;
      }
    }
    std::vector<int32_t> seen_at(cm_->num_modes, -1), walk;
    int32_t x = start;
    while (seen_at[x] < 0) {
      seen_at[x] = static_cast<int32_t>(walk.size());
      walk.push_back(x);
      int32_t next = -1;
      for (const int32_t* p = cm_->mode_parents.begin(x); p != cm_->mode_parents.end(x); ++p) {
        if (indeg[*p] > 0) {
          next = *p;
          break;
        }
      }
      EMAPHM_CHECK(next >= 0, "mode cycle walk lost the cycle");
      x = next;
    }
    std::vector<std::string> names;
    for (std::size_t k = walk.size(); k-- > static_cast<std::size_t>(seen_at[x]);) {
      names.push_back(m.failure_modes[walk[k]].id);
    }
    names.push_back(m.failure_modes[walk.back()].id);
    const FailureMode& f = m.failure_modes[x];
    SourceMark mark = f.mark;
    std::string key = f.key + ".causes";
    for (const Ref& c : f.causes) {
      auto it = ids_.find(c.id);
      if (it != ids_.end() && it->second.kind == Kind::kFailureMode &&
          it->second.index == walk.back()) {
        mark = c.mark;
        key = c.key;
        break;
      }
    }
    p_->errors.emplace_back(mark, key,
                            fmt::format("cycle in failure-mode causes: {} (mode -> mode causes "
                                        "must form a directed acyclic graph)",
                                        fmt::join(names, " -> ")));
  }

  void Events() {
    const Model& m = cm_->model;
    const int32_t ns = cm_->num_symptoms;
    const int32_t ne = cm_->num_effects;
    cm_->event_block.assign(cm_->num_nodes(), -1);
    for (int32_t i = 0; i < cm_->num_modes; ++i) cm_->event_block[i] = cm_->mode_block[i];
    auto handle = [&](const Event& e, int32_t node) {
      if (e.block) cm_->event_block[node] = Resolve(*e.block, {Kind::kBlock}, "block").second;
    };
    for (int32_t i = 0; i < ns; ++i) handle(m.symptoms[i], cm_->symptom_node(i));
    for (int32_t i = 0; i < ne; ++i) handle(m.effects[i], cm_->effect_node(i));
    auto links = [&](const Event& e, int32_t node) {
      for (const Ref& r : e.leads_to) {
        const int32_t to =
            EventNode(Resolve(r, {Kind::kSymptom, Kind::kEffect}, "symptom or effect"));
        if (to < 0) continue;
        if (to == node) {
          p_->errors.emplace_back(r.mark, r.key, "an event cannot lead to itself");
          continue;
        }
        const int32_t a = cm_->event_block[node];
        const int32_t b = cm_->event_block[to];
        if (!MayPropagate(a, b)) {
          p_->errors.emplace_back(
              r.mark, r.key,
              fmt::format("'{}' on block '{}' leads to '{}' on block '{}', but no connection "
                          "joins them (add a connection {} -> {})",
                          e.id, m.blocks[a].id, r.id, m.blocks[b].id, m.blocks[a].id,
                          m.blocks[b].id));
        }
        causal_.emplace_back(node, to);
      }
    };
    for (int32_t i = 0; i < ns; ++i) links(m.symptoms[i], cm_->symptom_node(i));
    for (int32_t i = 0; i < ne; ++i) links(m.effects[i], cm_->effect_node(i));
    cm_->causal_out = Csr::FromPairs(cm_->num_nodes(), causal_);
    cm_->causal_in = cm_->causal_out.Transposed(cm_->num_nodes());
  }

  void Tests() {
    const Model& m = cm_->model;
    const int32_t ns = cm_->num_sensors;
    const int32_t na = cm_->num_algorithms;
    const int32_t nt = ns + na;
    cm_->test_is_sensor.assign(nt, 0);
    cm_->test_pd.assign(nt, 1.0);
    cm_->test_pfa.assign(nt, 0.0);
    cm_->test_cost.assign(nt, 0.0);
    cm_->test_weight_kg.assign(nt, 0.0);
    cm_->test_baseline.assign(nt, 0);
    cm_->test_prognostic.assign(nt, 0);
    cm_->test_lead_time_h.assign(nt, 0.0);
    std::vector<std::pair<int32_t, int32_t>> test_nodes;
    std::vector<std::vector<int32_t>> sensor_nodes(ns);
    for (int32_t s = 0; s < ns; ++s) {
      const Sensor& sensor = m.sensors[s];
      cm_->test_is_sensor[s] = 1;
      cm_->test_cost[s] = sensor.cost;
      cm_->test_weight_kg[s] = sensor.weight_kg;
      cm_->test_baseline[s] = sensor.baseline ? 1 : 0;
      if (sensor.block) (void)Resolve(*sensor.block, {Kind::kBlock}, "block");
      for (const Ref& r : sensor.observes) {
        auto res = ids_.find(r.id);
        if (res != ids_.end() && res->second.kind == Kind::kFailureMode) {
          p_->errors.emplace_back(r.mark, r.key,
                                  fmt::format("sensors observe symptoms or effects; '{}' is a "
                                              "failure mode (use an algorithm's 'detects')",
                                              r.id));
          continue;
        }
        const int32_t node =
            EventNode(Resolve(r, {Kind::kSymptom, Kind::kEffect}, "symptom or effect"));
        if (node >= 0) {
          test_nodes.emplace_back(s, node);
          sensor_nodes[s].push_back(node);
        }
      }
      if (sensor.observes.empty()) {
        p_->warnings.emplace_back(sensor.mark, sensor.key,
                                  fmt::format("sensor '{}' observes nothing", sensor.id));
      }
    }
    std::vector<std::pair<int32_t, int32_t>> alg_sensors;
    for (int32_t a = 0; a < na; ++a) {
      const Algorithm& alg = m.algorithms[a];
      const int32_t t = ns + a;
      cm_->test_pd[t] = alg.detection_probability;
      cm_->test_pfa[t] = alg.false_alarm_probability;
      cm_->test_cost[t] = alg.cost;
      cm_->test_weight_kg[t] = alg.weight_kg;
      cm_->test_baseline[t] = alg.baseline ? 1 : 0;
      cm_->test_prognostic[t] = alg.type == AlgorithmType::kPrognostic ? 1 : 0;
      cm_->test_lead_time_h[t] = alg.lead_time_h;
      for (const Ref& r : alg.sensors) {
        const int32_t s = Resolve(r, {Kind::kSensor}, "sensor").second;
        if (s >= 0) alg_sensors.emplace_back(a, s);
      }
      if (alg.detects.empty() && alg.sensors.empty()) {
        p_->errors.emplace_back(
            alg.mark, alg.key + ".detects",
            fmt::format("algorithm '{}' has neither sensors nor detects", alg.id));
      }
      if (alg.detects.empty()) {
        for (const Ref& r : alg.sensors) {
          auto it = ids_.find(r.id);
          if (it == ids_.end() || it->second.kind != Kind::kSensor) continue;
          for (int32_t node : sensor_nodes[it->second.index]) test_nodes.emplace_back(t, node);
        }
      }
      for (const Ref& r : alg.detects) {
        const int32_t node =
            EventNode(Resolve(r, {Kind::kFailureMode, Kind::kSymptom, Kind::kEffect},
                              "failure mode, symptom or effect"));
        if (node >= 0) test_nodes.emplace_back(t, node);
      }
    }
    cm_->algorithm_sensors = Csr::FromPairs(na, std::move(alg_sensors));
    cm_->test_nodes = Csr::FromPairs(nt, std::move(test_nodes));
    cm_->node_tests = cm_->test_nodes.Transposed(cm_->num_nodes());
  }

  void Tasks() {
    const Model& m = cm_->model;
    std::vector<std::pair<int32_t, int32_t>> pairs;
    for (int32_t k = 0; k < cm_->num_tasks; ++k) {
      const MaintenanceTask& task = m.maintenance[k];
      for (const Ref& r : task.addresses) {
        const int32_t i = Resolve(r, {Kind::kFailureMode}, "failure mode").second;
        if (i >= 0) pairs.emplace_back(k, i);
      }
      for (const Ref& r : task.lrus) {
        const int32_t b = Resolve(r, {Kind::kBlock}, "block").second;
        if (b < 0) continue;
        for (int32_t i = 0; i < cm_->num_modes; ++i) {
          if (cm_->mode_block[i] >= 0 && IsAncestorOrSelf(b, cm_->mode_block[i])) {
            pairs.emplace_back(k, i);
          }
        }
      }
    }
    cm_->task_modes = Csr::FromPairs(cm_->num_tasks, std::move(pairs));
    cm_->mode_tasks = cm_->task_modes.Transposed(cm_->num_modes);
  }

  void CheckSettings() {
    const ModelSettings& s = cm_->model.settings;
    if (!s.risk.empty() && !s.levels.empty() && s.risk[0].size() != s.levels.size()) {
      p_->errors.emplace_back(SourceMark{cm_->model.files.empty() ? "" : cm_->model.files[0], 0, 0},
                              "analysis.criticality.risk_matrix",
                              fmt::format("the risk matrix has {} columns but {} occurrence "
                                          "levels are defined",
                                          s.risk[0].size(), s.levels.size()));
    }
  }

  CompiledModel* cm_;
  Problems* p_;
  std::unordered_map<std::string, Entry> ids_;
  std::unordered_set<uint64_t> connected_;
  std::vector<std::pair<int32_t, int32_t>> mode_pairs_;
  std::vector<std::pair<int32_t, int32_t>> causal_;
};

}  // namespace

CompiledModel Compile(Model model, Problems* problems) {
  CompiledModel cm;
  cm.model = std::move(model);
  Compiler(&cm, problems).Run();
  return cm;
}

}  // namespace emaphm::design
