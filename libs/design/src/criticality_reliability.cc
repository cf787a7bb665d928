// Criticality, reliability and reachability analyses.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

std::vector<OccurrenceLevel> DefaultLevels(OccurrenceMethod method) {
  if (method == OccurrenceMethod::kMil1629a) {
    return {{"A", "Frequent", 0.20},
            {"B", "Reasonably probable", 0.10},
            {"C", "Occasional", 0.01},
            {"D", "Remote", 0.001},
            {"E", "Extremely unlikely", 0.0}};
  }
  return {{"A", "Frequent", 100.0},
          {"B", "Reasonably probable", 10.0},
          {"C", "Occasional", 1.0},
          {"D", "Remote", 0.1},
          {"E", "Extremely unlikely", 0.0}};
}

std::vector<std::vector<RiskRegion>> DefaultRiskMatrix(std::size_t levels) {
  using R = RiskRegion;
  // Rows: severity I..IV; columns: levels A (frequent) .. E (extremely unlikely).
  static const R kFive[4][5] = {{R::kHigh, R::kHigh, R::kHigh, R::kHigh, R::kMedium},
                                {R::kHigh, R::kHigh, R::kHigh, R::kMedium, R::kLow},
                                {R::kHigh, R::kMedium, R::kMedium, R::kLow, R::kLow},
                                {R::kMedium, R::kLow, R::kLow, R::kLow, R::kLow}};
  std::vector<std::vector<RiskRegion>> out(4, std::vector<RiskRegion>(levels, R::kLow));
  for (std::size_t s = 0; s < 4; ++s) {
    for (std::size_t l = 0; l < levels; ++l) {
      // Map level l of `levels` onto the 5-column template by relative position.
      const std::size_t col = levels <= 1 ? 0 : (l * 4 + (levels - 1) / 2) / (levels - 1);
      out[s][l] = kFive[s][std::min<std::size_t>(col, 4)];
    }
  }
  return out;
}

CriticalityOptions CriticalityOptions::FromModel(const ModelSettings& s) {
  CriticalityOptions o;
  o.operating_time_h = s.operating_time_h;
  o.method = s.occurrence_method;
  o.levels = s.levels;
  o.risk = s.risk;
  return o;
}

bool CriticalityOptions::IsValid(std::string* error) const {
  if (!(operating_time_h > 0) || !std::isfinite(operating_time_h)) {
    *error = "operating_time_h must be > 0";
    return false;
  }
  const std::size_t nl = levels.empty() ? 5 : levels.size();
  for (std::size_t i = 1; i < levels.size(); ++i) {
    if (!(levels[i].min < levels[i - 1].min)) {
      *error = "occurrence levels must have decreasing limits";
      return false;
    }
  }
  if (!levels.empty() && levels.back().min != 0.0) {
    *error = "the last occurrence level must have min 0";
    return false;
  }
  if (!risk.empty()) {
    if (risk.size() != 4) {
      *error = "the risk matrix needs 4 severity rows";
      return false;
    }
    for (const auto& row : risk) {
      if (row.size() != nl) {
        *error = fmt::format("each risk-matrix row needs {} columns (one per level)", nl);
        return false;
      }
    }
  }
  return true;
}

double ModeHazard(const CompiledModel& model, int32_t mode, double t_h) {
  const FailureMode& f = model.model.failure_modes[mode];
  if (t_h <= 0) return 0.0;
  if (f.life.weibull) return f.mode_ratio * std::pow(t_h / f.life.scale_h, f.life.shape);
  return f.mode_ratio * f.life.rate_per_mh * 1e-6 * t_h;
}

CriticalityResult AnalyzeCriticality(const CompiledModel& model,
                                     const CriticalityOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  CriticalityResult r;
  r.operating_time_h = options.operating_time_h;
  r.method = options.method;
  r.levels = options.levels.empty() ? DefaultLevels(options.method) : options.levels;
  r.risk = options.risk.empty() ? DefaultRiskMatrix(r.levels.size()) : options.risk;
  const int32_t nm = model.num_modes;
  const std::size_t nl = r.levels.size();
  r.modes.resize(nm);
  r.cells.assign(4, std::vector<std::vector<int32_t>>(nl));
  r.item.assign(model.num_blocks(), {0.0, 0.0, 0.0, 0.0});
  double log_survive_all = 0.0;
  for (int32_t i = 0; i < nm; ++i) {
    ModeCriticality& c = r.modes[i];
    const FailureMode& f = model.model.failure_modes[i];
    c.mode_rate = model.mode_rate[i];
    c.hazard = ModeHazard(model, i, options.operating_time_h);
    c.probability = -std::expm1(-c.hazard);
    c.cm = f.effect_probability * 1e6 * c.hazard;
    log_survive_all += -c.hazard;
  }
  const double p_total = -std::expm1(log_survive_all);
  for (int32_t i = 0; i < nm; ++i) {
    ModeCriticality& c = r.modes[i];
    const FailureMode& f = model.model.failure_modes[i];
    c.share = p_total > 0 ? c.probability / p_total : 0.0;
    const double x = options.method == OccurrenceMethod::kMil1629a ? c.share : c.mode_rate;
    c.level = static_cast<int>(nl) - 1;
    for (std::size_t l = 0; l < nl; ++l) {
      if (x >= r.levels[l].min) {
        c.level = static_cast<int>(l);
        break;
      }
    }
    c.region = r.risk[f.severity - 1][c.level];
    r.cells[f.severity - 1][c.level].push_back(i);
    if (model.mode_block[i] >= 0) r.item[model.mode_block[i]][f.severity - 1] += c.cm;
    if (c.region == RiskRegion::kHigh) r.high_risk.push_back(i);
    if (c.region == RiskRegion::kMedium) r.medium_risk.push_back(i);
  }
  auto by_cm = [&r](int32_t a, int32_t b) {
    if (r.modes[a].cm != r.modes[b].cm) return r.modes[a].cm > r.modes[b].cm;
    return a < b;
  };
  std::sort(r.high_risk.begin(), r.high_risk.end(), by_cm);
  std::sort(r.medium_risk.begin(), r.medium_risk.end(), by_cm);
  return r;
}

// ---------------------------------------------------------------------------------------------

ReliabilityOptions ReliabilityOptions::FromModel(const ModelSettings& s) {
  ReliabilityOptions o;
  const int n = std::max(1, s.reliability_steps);
  o.times_h.resize(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) o.times_h[k] = s.reliability_horizon_h * k / n;
  return o;
}

bool ReliabilityOptions::IsValid(std::string* error) const {
  if (times_h.empty()) {
    *error = "the time grid is empty";
    return false;
  }
  for (std::size_t k = 0; k < times_h.size(); ++k) {
    if (!(times_h[k] >= 0) || !std::isfinite(times_h[k]) ||
        (k > 0 && !(times_h[k] > times_h[k - 1]))) {
      *error = "the time grid must be finite, >= 0 and strictly increasing";
      return false;
    }
  }
  return true;
}

ReliabilityResult AnalyzeReliability(const CompiledModel& model,
                                     const ReliabilityOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  ReliabilityResult r;
  r.times_h = options.times_h;
  const std::size_t nt = r.times_h.size();
  const int32_t nm = model.num_modes;
  std::vector<double> hazard(static_cast<std::size_t>(nm) * nt);
  r.mode_reliability.resize(hazard.size());
  std::vector<double> system_hazard(nt, 0.0);
  for (int32_t i = 0; i < nm; ++i) {
    for (std::size_t k = 0; k < nt; ++k) {
      const double h = ModeHazard(model, i, r.times_h[k]);
      hazard[i * nt + k] = h;
      r.mode_reliability[i * nt + k] = std::exp(-h);
      system_hazard[k] += h;
    }
  }
  r.system.resize(nt);
  r.sensors.resize(nt);
  double sensor_rate = 0.0;
  for (const Sensor& s : model.model.sensors) sensor_rate += s.rate_per_mh * 1e-6;
  for (std::size_t k = 0; k < nt; ++k) {
    r.system[k] = std::exp(-system_hazard[k]);
    r.sensors[k] = std::exp(-sensor_rate * r.times_h[k]);
  }

  // Count maximal paths: paths(m) = 1 for a leaf, else sum of paths(child) (saturating).
  constexpr uint64_t kCap = uint64_t{1} << 63;
  std::vector<uint64_t> count(nm, 0);
  for (auto it = model.mode_topo.rbegin(); it != model.mode_topo.rend(); ++it) {
    const int32_t m = *it;
    if (model.mode_children.degree(m) == 0) {
      count[m] = 1;
      continue;
    }
    uint64_t c = 0;
    for (const int32_t* p = model.mode_children.begin(m); p != model.mode_children.end(m); ++p) {
      c = (kCap - c < count[*p]) ? kCap : c + count[*p];
    }
    count[m] = c;
  }
  for (int32_t m = 0; m < nm; ++m) {
    if (model.mode_parents.degree(m) == 0) {
      r.total_paths = (kCap - r.total_paths < count[m]) ? kCap : r.total_paths + count[m];
    }
  }

  // Enumerate root-to-leaf chains by iterative DFS, carrying the prefix hazard sums.
  struct Frame {
    int32_t mode;
    int32_t next_child;
  };
  std::vector<Frame> stack;
  std::vector<double> prefix;  // (depth+1) x nt
  for (int32_t root = 0; root < nm && r.paths.size() < options.max_paths; ++root) {
    if (model.mode_parents.degree(root) != 0) continue;
    stack.assign(1, Frame{root, 0});
    prefix.assign(hazard.begin() + static_cast<std::ptrdiff_t>(root * nt),
                  hazard.begin() + static_cast<std::ptrdiff_t>((root + 1) * nt));
    while (!stack.empty() && r.paths.size() < options.max_paths) {
      Frame& top = stack.back();
      const int32_t deg = model.mode_children.degree(top.mode);
      if (deg == 0) {
        FaultPath path;
        path.root_block = model.mode_block[root];
        path.modes.reserve(stack.size());
        for (const Frame& f : stack) path.modes.push_back(f.mode);
        path.reliability.resize(nt);
        const double* h = prefix.data() + (stack.size() - 1) * nt;
        for (std::size_t k = 0; k < nt; ++k) path.reliability[k] = std::exp(-h[k]);
        r.paths.push_back(std::move(path));
      }
      if (top.next_child >= deg) {
        stack.pop_back();
        prefix.resize(stack.size() * nt);
        continue;
      }
      const int32_t child = model.mode_children.begin(top.mode)[top.next_child++];
      const std::size_t base = (stack.size() - 1) * nt;
      prefix.resize(base + 2 * nt);
      for (std::size_t k = 0; k < nt; ++k) {
        prefix[base + nt + k] = prefix[base + k] + hazard[child * nt + k];
      }
      stack.push_back(Frame{child, 0});
    }
  }
  r.paths_truncated = r.paths.size() < r.total_paths;
  std::stable_sort(r.paths.begin(), r.paths.end(), [](const FaultPath& a, const FaultPath& b) {
    return a.root_block < b.root_block;
  });
  return r;
}

// ---------------------------------------------------------------------------------------------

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

}  // namespace

ReachabilityResult AnalyzeReachability(const CompiledModel& model,
                                       const ReachabilityOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  ReachabilityResult r;
  r.target = options.target;
  int32_t index = -1;
  if (!model.Find(options.target, &r.target_kind, &index)) {
    throw InputError(
        SourceMark{}, "--target",
        fmt::format("no block, failure mode, symptom or effect '{}' in the model", options.target));
  }
  std::vector<int32_t> seeds;
  if (r.target_kind == "failure_mode") {
    seeds.push_back(index);
  } else if (r.target_kind == "symptom") {
    seeds.push_back(model.symptom_node(index));
  } else if (r.target_kind == "effect") {
    seeds.push_back(model.effect_node(index));
  } else if (r.target_kind == "block") {
    // The block and everything inside it.
    std::vector<uint8_t> inside(model.num_blocks(), 0);
    std::vector<int32_t> q{index};
    inside[index] = 1;
    for (std::size_t k = 0; k < q.size(); ++k) {
      for (const int32_t* p = model.block_children.begin(q[k]); p != model.block_children.end(q[k]);
           ++p) {
        inside[*p] = 1;
        q.push_back(*p);
      }
    }
    for (int32_t v = 0; v < model.num_nodes(); ++v) {
      if (model.event_block[v] >= 0 && inside[model.event_block[v]]) seeds.push_back(v);
    }
  } else {
    throw InputError(SourceMark{}, "--target",
                     fmt::format("'{}' is a {}; reachability targets are blocks, failure modes, "
                                 "symptoms or effects",
                                 options.target, r.target_kind));
  }
  const int32_t nv = model.num_nodes();
  std::vector<uint8_t> mark_down(nv, 0), mark_up(nv, 0);
  std::vector<int32_t> down, up;
  Bfs(model.causal_out, seeds, &mark_down, &down);
  Bfs(model.causal_in, seeds, &mark_up, &up);
  // The symptoms and effects of upstream modes are upstream evidence (diagnostic opportunities
  // for the causes) unless they are also consequences of the target.
  const std::size_t n_up = up.size();
  for (std::size_t k = 0; k < n_up; ++k) {
    if (model.kind(up[k]) != NodeKind::kFailureMode) continue;
    std::vector<int32_t> queue{up[k]};
    for (std::size_t q = 0; q < queue.size(); ++q) {
      for (const int32_t* p = model.causal_out.begin(queue[q]); p != model.causal_out.end(queue[q]);
           ++p) {
        if (*p < model.num_modes || mark_up[*p] || mark_down[*p]) continue;
        mark_up[*p] = 1;
        up.push_back(*p);
        queue.push_back(*p);
      }
    }
  }
  Attach(model, seeds, &r.at_target, true);
  Attach(model, up, &r.upstream, true);
  Attach(model, down, &r.downstream, true);
  return r;
}

}  // namespace emaphm::design
