// Prognostic coverage and the sensor/algorithm trade study.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

const char* ToString(CoverageCondition c) {
  switch (c) {
    case CoverageCondition::kOk:
      return "ok";
    case CoverageCondition::kWarning:
      return "warning";
    case CoverageCondition::kAlarm:
      return "alarm";
  }
  return "?";
}

const char* ToString(TradeMethod m) {
  switch (m) {
    case TradeMethod::kAuto:
      return "auto";
    case TradeMethod::kGreedy:
      return "greedy";
    case TradeMethod::kExact:
      return "exact";
  }
  return "?";
}

CoverageOptions CoverageOptions::FromModel(const ModelSettings& s) {
  CoverageOptions o;
  o.required_lead_time_h = s.required_lead_time_h;
  o.critical_ok = s.critical_ok;
  o.critical_warning = s.critical_warning;
  o.other_ok = s.other_ok;
  o.other_warning = s.other_warning;
  return o;
}

bool CoverageOptions::IsValid(const CompiledModel& model, std::string* error) const {
  if (!(required_lead_time_h > 0)) {
    *error = "required_lead_time_h must be > 0";
    return false;
  }
  auto in01 = [](double x) { return x >= 0 && x <= 1; };
  if (!in01(critical_ok) || !in01(critical_warning) || !in01(other_ok) || !in01(other_warning) ||
      critical_warning > critical_ok || other_warning > other_ok) {
    *error = "coverage thresholds must lie in [0, 1] with warning <= ok";
    return false;
  }
  if (!fitted.empty() && static_cast<int32_t>(fitted.size()) != model.num_tests()) {
    *error = "fitted must have one entry per test";
    return false;
  }
  return true;
}

namespace {

/// Effectiveness e_p = pd_p * min(1, L_p / L_req) of each prognostic test (0 for others).
std::vector<double> PrognosticEffectiveness(const CompiledModel& m, double required_lead_time_h) {
  std::vector<double> e(m.num_tests(), 0.0);
  for (int32_t t = 0; t < m.num_tests(); ++t) {
    if (m.test_prognostic[t]) {
      e[t] = m.test_pd[t] * std::min(1.0, m.test_lead_time_h[t] / required_lead_time_h);
    }
  }
  return e;
}

/// cov[m] = local prognostic tests of m united with cov of every mode that causes m.
BitMatrix CoverageSets(const CompiledModel& m, const Signatures& sig,
                       const std::vector<uint64_t>& prog_mask) {
  BitMatrix cov(m.num_modes, m.num_tests());
  const int32_t words = cov.words;
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const uint64_t* src = sig.local.row(i);
    uint64_t* dst = cov.row(i);
    for (int32_t w = 0; w < words; ++w) dst[w] = src[w] & prog_mask[w];
  }
  for (int32_t i : m.mode_topo) {
    uint64_t* dst = cov.row(i);
    for (const int32_t* p = m.mode_parents.begin(i); p != m.mode_parents.end(i); ++p) {
      const uint64_t* src = cov.row(*p);
      for (int32_t w = 0; w < words; ++w) dst[w] |= src[w];
    }
  }
  return cov;
}

std::vector<uint64_t> PrognosticMask(const CompiledModel& m, std::vector<uint64_t> mask) {
  for (int32_t t = 0; t < m.num_tests(); ++t) {
    if (!m.test_prognostic[t]) mask[t >> 6] &= ~(uint64_t{1} << (t & 63));
  }
  return mask;
}

}  // namespace

CoverageResult AnalyzeCoverage(const CompiledModel& m, const CriticalityResult& crit,
                               const CoverageOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(m, &error), error);
  EMAPHM_CHECK(static_cast<int32_t>(crit.modes.size()) == m.num_modes,
               "criticality result of another model");
  const Signatures sig = ComputeSignatures(m);
  const std::vector<uint64_t> mask =
      PrognosticMask(m, EffectiveTestMask(m, options.fitted, /*sensors_as_tests=*/false));
  const BitMatrix cov = CoverageSets(m, sig, mask);
  const std::vector<double> e = PrognosticEffectiveness(m, options.required_lead_time_h);
  CoverageResult r;
  r.modes.resize(m.num_modes);
  for (int32_t i = 0; i < m.num_modes; ++i) {
    ModeCoverage& c = r.modes[i];
    const FailureMode& f = m.model.failure_modes[i];
    double miss = 1.0;
    const uint64_t* row = cov.row(i);
    for (int32_t w = 0; w < cov.words; ++w) {
      for (uint64_t x = row[w]; x; x &= x - 1) {
        const int32_t t = w * 64 + std::countr_zero(x);
        c.algorithms.push_back(t);
        miss *= 1.0 - e[t];
      }
    }
    c.coverage = 1.0 - miss;
    c.region = crit.modes[i].region;
    c.area = f.safety_critical ? "sc" : f.flight_critical ? "fc" : "-";
    const bool critical = f.safety_critical || f.flight_critical;
    const double ok = critical ? options.critical_ok : options.other_ok;
    const double warn = critical ? options.critical_warning : options.other_warning;
    if (c.coverage >= ok) {
      c.condition = CoverageCondition::kOk;
    } else if (c.coverage >= warn || c.region == RiskRegion::kLow) {
      c.condition = CoverageCondition::kWarning;  // alarm only in the medium and high regions
    } else {
      c.condition = CoverageCondition::kAlarm;
    }
    const int area = f.safety_critical ? 0 : f.flight_critical ? 1 : 2;
    ++r.counts[area][static_cast<int>(c.condition)];
    r.mean_weighted += m.mode_weight[i] * c.coverage;
  }
  r.levels = crit.levels;
  r.risk = crit.risk;
  r.cells = crit.cells;
  r.by_coverage.resize(m.num_modes);
  std::iota(r.by_coverage.begin(), r.by_coverage.end(), 0);
  std::stable_sort(r.by_coverage.begin(), r.by_coverage.end(), [&r](int32_t a, int32_t b) {
    return r.modes[a].coverage < r.modes[b].coverage;
  });
  return r;
}

// ---------------------------------------------------------------------------------------------
// Trade study

TradeOptions TradeOptions::FromModel(const ModelSettings& s) {
  TradeOptions o;
  o.budget_cost = s.budget_cost;
  o.budget_weight_kg = s.budget_weight_kg;
  o.weight_detection = s.weight_detection;
  o.weight_isolation = s.weight_isolation;
  o.weight_coverage = s.weight_coverage;
  o.required_lead_time_h = s.required_lead_time_h;
  return o;
}

bool TradeOptions::IsValid(std::string* error) const {
  if (!(budget_cost >= 0) || !(budget_weight_kg >= 0)) {
    *error = "budgets must be >= 0 (0 = unlimited)";
    return false;
  }
  if (!(weight_detection >= 0) || !(weight_isolation >= 0) || !(weight_coverage >= 0) ||
      weight_detection + weight_isolation + weight_coverage <= 0) {
    *error = "objective weights must be >= 0 and not all zero";
    return false;
  }
  if (max_exact_candidates < 0 || max_exact_candidates > 24) {
    *error = "max_exact_candidates must be in [0, 24]";
    return false;
  }
  if (!(required_lead_time_h > 0)) {
    *error = "required_lead_time_h must be > 0";
    return false;
  }
  return true;
}

namespace {

/// Evaluation context shared by the exact and greedy searches.
class Evaluator {
 public:
  Evaluator(const CompiledModel& m, const Signatures& sig, const TradeOptions& o)
      : m_(m), sig_(sig), o_(o), e_(PrognosticEffectiveness(m, o.required_lead_time_h)) {
    std::vector<uint64_t> all(static_cast<std::size_t>((m.num_tests() + 63) / 64), ~uint64_t{0});
    cov_ = CoverageSets(m, sig, PrognosticMask(m, all));
  }

  TradePoint Evaluate(const std::vector<uint8_t>& fitted) {
    ++evaluations_;
    TradePoint p;
    const std::vector<uint64_t> mask = EffectiveTestMask(m_, fitted, o_.sensors_as_tests);
    const std::vector<uint64_t> prog = PrognosticMask(m_, mask);
    const int32_t words = sig_.full.words;
    const int32_t nm = m_.num_modes;
    keys_.resize(static_cast<std::size_t>(nm));
    scratch_.resize(static_cast<std::size_t>(nm) * words);
    for (int32_t i = 0; i < nm; ++i) {
      const uint64_t* s = sig_.full.row(i);
      uint64_t* d = scratch_.data() + static_cast<std::size_t>(i) * words;
      uint64_t h = 0x9E3779B97F4A7C15ULL;
      bool any = false;
      for (int32_t w = 0; w < words; ++w) {
        d[w] = s[w] & mask[w];
        any |= d[w] != 0;
        h = (h ^ d[w]) * 0xBF58476D1CE4E5B9ULL;
        h ^= h >> 29;
      }
      keys_[i] = {any ? h : 0, i};
      if (any) p.detection += m_.mode_weight[i];
      double miss = 1.0;
      const uint64_t* c = cov_.row(i);
      for (int32_t w = 0; w < words; ++w) {
        for (uint64_t x = c[w] & prog[w]; x; x &= x - 1)
          miss *= 1.0 - e_[w * 64 + std::countr_zero(x)];
      }
      p.coverage += m_.mode_weight[i] * (1.0 - miss);
    }
    // Isolated = detected and no other mode with the same masked signature.
    std::sort(keys_.begin(), keys_.end());
    auto same = [&](int32_t a, int32_t b) {
      const uint64_t* x = scratch_.data() + static_cast<std::size_t>(a) * words;
      const uint64_t* y = scratch_.data() + static_cast<std::size_t>(b) * words;
      return std::equal(x, x + words, y);
    };
    for (std::size_t k = 0; k < keys_.size();) {
      std::size_t end = k + 1;
      while (end < keys_.size() && keys_[end].first == keys_[k].first) ++end;
      if (keys_[k].first != 0) {
        for (std::size_t a = k; a < end; ++a) {
          bool unique = true;
          for (std::size_t b = k; b < end && unique; ++b) {
            if (a != b && same(keys_[a].second, keys_[b].second)) unique = false;
          }
          if (unique) p.isolation += m_.mode_weight[keys_[a].second];
        }
      }
      k = end;
    }
    for (int32_t t = 0; t < m_.num_tests(); ++t) {
      if (fitted[t] && !m_.test_baseline[t]) {  // budgets cover the chosen items only
        p.cost += m_.test_cost[t];
        p.weight_kg += m_.test_weight_kg[t];
        p.selected.push_back(t);
      }
    }
    p.objective = Objective(p);
    return p;
  }

  [[nodiscard]] double Objective(const TradePoint& p) const {
    const double wsum = o_.weight_detection + o_.weight_isolation + o_.weight_coverage;
    return (o_.weight_detection * p.detection + o_.weight_isolation * p.isolation +
            o_.weight_coverage * p.coverage) /
           wsum;
  }

  [[nodiscard]] int64_t evaluations() const { return evaluations_; }
  [[nodiscard]] const BitMatrix& cov() const { return cov_; }
  [[nodiscard]] const std::vector<double>& effectiveness() const { return e_; }

 private:
  const CompiledModel& m_;
  const Signatures& sig_;
  const TradeOptions& o_;
  std::vector<double> e_;
  BitMatrix cov_;
  std::vector<std::pair<uint64_t, int32_t>> keys_;
  std::vector<uint64_t> scratch_;
  int64_t evaluations_ = 0;
};

bool WithinBudget(const TradeOptions& o, double cost, double weight) {
  const double tol = 1e-9;
  if (o.budget_cost > 0 && cost > o.budget_cost * (1 + tol)) return false;
  if (o.budget_weight_kg > 0 && weight > o.budget_weight_kg * (1 + tol)) return false;
  return true;
}

/// Non-dominated points: increasing cost with strictly increasing isolation.
std::vector<TradePoint> ParetoFront(std::vector<TradePoint> points) {
  std::sort(points.begin(), points.end(), [](const TradePoint& a, const TradePoint& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.isolation != b.isolation) return a.isolation > b.isolation;
    if (a.objective != b.objective) return a.objective > b.objective;
    return a.selected < b.selected;
  });
  std::vector<TradePoint> front;
  double best = -1.0;
  for (TradePoint& p : points) {
    if (p.isolation > best + 1e-12) {
      best = p.isolation;
      front.push_back(std::move(p));
    }
  }
  return front;
}

/// Incremental greedy state: current ambiguity groups, coverage misses and the inverse index
/// (test -> modes whose full signature / coverage set contains it).
class Greedy {
 public:
  Greedy(const CompiledModel& m, const Signatures& sig, const TradeOptions& o, Evaluator* ev)
      : m_(m), sig_(sig), o_(o), ev_(ev) {
    const int32_t nt = m.num_tests();
    std::vector<std::pair<int32_t, int32_t>> pairs, cov_pairs;
    for (int32_t i = 0; i < m.num_modes; ++i) {
      const uint64_t* s = sig.full.row(i);
      const uint64_t* c = ev->cov().row(i);
      for (int32_t w = 0; w < sig.full.words; ++w) {
        for (uint64_t x = s[w]; x; x &= x - 1) pairs.emplace_back(w * 64 + std::countr_zero(x), i);
        for (uint64_t x = c[w]; x; x &= x - 1) {
          cov_pairs.emplace_back(w * 64 + std::countr_zero(x), i);
        }
      }
    }
    test_modes_ = Csr::FromPairs(nt, std::move(pairs));
    test_cov_modes_ = Csr::FromPairs(nt, std::move(cov_pairs));
    key_.assign(m.num_modes, 0);
    prod_.assign(m.num_modes, 1.0);
    sensor_algs_ = m.algorithm_sensors.Transposed(m.num_sensors);
    group_count_.assign(m.num_modes + 1, 0);
    group_touch_weight_.assign(m.num_modes + 1, 0.0);
  }

  /// Greedy forward selection by objective gain per unit cost. With `lazy`, stale gains are
  /// kept in a max-heap and only the top is re-evaluated (CELF); see docs/design-model.md.
  TradeResult Run(std::vector<uint8_t> fitted, bool lazy) {
    TradeResult r;
    const int32_t nt = m_.num_tests();
    Rebuild(fitted);
    TradePoint current = ev_->Evaluate(fitted);
    r.greedy_path.push_back(current);
    struct Entry {
      double ratio, gain;
      int32_t c;
      int32_t stamp;
    };
    auto less = [](const Entry& a, const Entry& b) {
      if (a.ratio != b.ratio) return a.ratio < b.ratio;
      if (a.gain != b.gain) return a.gain < b.gain;
      return a.c > b.c;
    };
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<Entry> heap;
    for (int32_t c = 0; c < nt; ++c) {
      if (!fitted[c]) heap.push_back({kInf, kInf, c, -1});
    }
    std::make_heap(heap.begin(), heap.end(), less);
    int32_t step = 0;
    std::vector<int32_t> move;
    while (true) {
      int32_t chosen = -1;
      if (lazy) {
        while (!heap.empty()) {
          std::pop_heap(heap.begin(), heap.end(), less);
          Entry e = heap.back();
          heap.pop_back();
          if (fitted[e.c]) continue;
          if (e.stamp == step) {
            if (e.gain > 1e-12) chosen = e.c;
            break;
          }
          double ratio = 0, gain = 0;
          if (!Score(fitted, current, e.c, &move, &ratio, &gain)) continue;  // over budget
          heap.push_back({ratio, gain, e.c, step});
          std::push_heap(heap.begin(), heap.end(), less);
        }
      } else {
        Entry best{0, 0, -1, step};
        for (int32_t c = 0; c < nt; ++c) {
          if (fitted[c]) continue;
          double ratio = 0, gain = 0;
          if (!Score(fitted, current, c, &move, &ratio, &gain) || !(gain > 1e-12)) continue;
          const Entry e{ratio, gain, c, step};
          if (best.c < 0 || less(best, e)) best = e;
        }
        chosen = best.c;
      }
      if (chosen < 0) break;
      // Re-score the chosen move to get its gain components, then update incrementally.
      double ratio = 0, gain = 0;
      EMAPHM_CHECK(Score(fitted, current, chosen, &move, &ratio, &gain), "chosen move lost");
      current.detection += last_det_;
      current.isolation += last_iso_;
      current.coverage += last_cov_;
      for (int32_t t : move) {
        current.cost += m_.test_cost[t];
        current.weight_kg += m_.test_weight_kg[t];
        current.selected.push_back(t);
      }
      std::sort(current.selected.begin(), current.selected.end());
      current.objective = ev_->Objective(current);
      for (int32_t t : move) {
        fitted[t] = 1;
        // Algorithms needing a newly fitted sensor got cheaper: re-evaluate them.
        if (lazy && t < m_.num_sensors) {
          for (const int32_t* p = sensor_algs_.begin(t); p != sensor_algs_.end(t); ++p) {
            const int32_t a = m_.num_sensors + *p;
            if (!fitted[a]) {
              heap.push_back({kInf, kInf, a, -1});
              std::push_heap(heap.begin(), heap.end(), less);
            }
          }
        }
      }
      ++step;
      Rebuild(fitted);
      r.greedy_path.push_back(current);
    }
    // The incremental bookkeeping must agree with a full evaluation of the final set.
    const TradePoint check = ev_->Evaluate(fitted);
    EMAPHM_CHECK(
        std::abs(check.objective - current.objective) < 1e-9 && check.selected == current.selected,
        "greedy incremental objective disagrees with the full evaluation");
    r.best = check;
    r.greedy_path.back() = check;
    return r;
  }

 private:
  /// The move for candidate c: c plus any sensor it needs that is not fitted yet.
  void Move(const std::vector<uint8_t>& fitted, int32_t c, std::vector<int32_t>* added) const {
    added->assign(1, c);
    if (c >= m_.num_sensors) {
      const int32_t a = c - m_.num_sensors;
      for (const int32_t* p = m_.algorithm_sensors.begin(a); p != m_.algorithm_sensors.end(a);
           ++p) {
        if (!fitted[*p]) added->push_back(*p);
      }
    }
  }

  /// Gain and gain per cost of candidate c; false if it does not fit the budget.
  bool Score(const std::vector<uint8_t>& fitted, const TradePoint& current, int32_t c,
             std::vector<int32_t>* move, double* ratio, double* gain) {
    Move(fitted, c, move);
    double cost = 0, weight = 0;
    for (int32_t t : *move) {
      cost += m_.test_cost[t];
      weight += m_.test_weight_kg[t];
    }
    if (!WithinBudget(o_, current.cost + cost, current.weight_kg + weight)) return false;
    NewTests(fitted, *move, &move_tests_);
    *gain = Gain(move_tests_);
    // Free moves first (largest gain), then the best gain per unit cost.
    *ratio =
        cost > 0 ? *gain / cost : (*gain > 1e-12 ? std::numeric_limits<double>::infinity() : 0.0);
    return true;
  }

  /// Tests that become effective when `added` is fitted on top of `fitted`.
  void NewTests(const std::vector<uint8_t>& fitted, const std::vector<int32_t>& added,
                std::vector<int32_t>* out) {
    out->clear();
    std::vector<uint8_t>& f = tmp_fitted_;
    f = fitted;
    for (int32_t t : added) f[t] = 1;
    for (int32_t t : added) {
      if (t < m_.num_sensors) {
        if (o_.sensors_as_tests) out->push_back(t);
        // Algorithms already fitted that this sensor enables.
        for (const int32_t* p = sensor_algs_.begin(t); p != sensor_algs_.end(t); ++p) {
          if (Enabled(f, *p) && !Effective(*p) &&
              std::find(out->begin(), out->end(), m_.num_sensors + *p) == out->end()) {
            out->push_back(m_.num_sensors + *p);
          }
        }
      } else if (Enabled(f, t - m_.num_sensors) &&
                 std::find(out->begin(), out->end(), t) == out->end()) {
        out->push_back(t);
      }
    }
  }

  bool Enabled(const std::vector<uint8_t>& f, int32_t a) const {
    if (!f[m_.num_sensors + a]) return false;
    for (const int32_t* p = m_.algorithm_sensors.begin(a); p != m_.algorithm_sensors.end(a); ++p) {
      if (!f[*p]) return false;
    }
    return true;
  }
  bool Effective(int32_t a) const {
    const int32_t t = m_.num_sensors + a;
    return (mask_[t >> 6] >> (t & 63)) & 1U;
  }

  /// Objective increase when the tests in `tests` become effective.
  double Gain(const std::vector<int32_t>& tests) {
    if (tests.empty()) {
      last_det_ = last_iso_ = last_cov_ = 0.0;
      return 0.0;
    }
    double d_det = 0, d_iso = 0;
    touched_.clear();
    const bool small = tests.size() <= 63;
    for (std::size_t j = 0; j < tests.size(); ++j) {
      const int32_t t = tests[j];
      for (const int32_t* p = test_modes_.begin(t); p != test_modes_.end(t); ++p) {
        if (key_[*p] == 0) touched_.push_back(*p);
        key_[*p] |= small ? (uint64_t{1} << j) : 1;
      }
    }
    if (tests.size() == 1) {
      // One new test: each touched group splits into (touched, rest); count per group.
      group_list_.clear();
      for (int32_t i : touched_) {
        const int32_t g1 = group_[i] + 1;
        if (group_count_[g1]++ == 0) group_list_.push_back(g1);
        group_touch_weight_[g1] += m_.mode_weight[i];
        if (g1 == 0) d_det += m_.mode_weight[i];
      }
      for (int32_t g1 : group_list_) {
        const int32_t cnt = group_count_[g1];
        const double tw = group_touch_weight_[g1];
        double new_single = cnt == 1 ? tw : 0.0;
        if (g1 > 0) {
          const int32_t g = g1 - 1;
          if (group_size_[g] - cnt == 1) new_single += group_weight_[g] - tw;
          d_iso += new_single - (group_size_[g] == 1 ? group_weight_[g] : 0.0);
        } else {
          d_iso += new_single;
        }
        group_count_[g1] = 0;
        group_touch_weight_[g1] = 0.0;
      }
      for (int32_t i : touched_) key_[i] = 0;
      return Finish(tests, d_det, d_iso);
    }
    // Split every touched group by key; sizes and weights per (group, key).
    split_.clear();
    for (int32_t i : touched_) {
      if (group_[i] < 0) d_det += m_.mode_weight[i];
      split_.push_back({static_cast<uint64_t>(group_[i] + 1), key_[i], i});
    }
    std::sort(split_.begin(), split_.end(), [](const SplitItem& a, const SplitItem& b) {
      return a.group != b.group ? a.group < b.group : a.key < b.key;
    });
    for (std::size_t k = 0; k < split_.size();) {
      const uint64_t g1 = split_[k].group;  // group + 1, 0 = undetected
      std::size_t end = k;
      int32_t touched_in_group = 0;
      double touched_weight = 0;
      double new_single = 0;
      while (end < split_.size() && split_[end].group == g1) {
        std::size_t e2 = end;
        double w = 0;
        while (e2 < split_.size() && split_[e2].group == g1 && split_[e2].key == split_[end].key) {
          w += m_.mode_weight[split_[e2].mode];
          ++e2;
        }
        if (e2 - end == 1) new_single += w;
        touched_in_group += static_cast<int32_t>(e2 - end);
        touched_weight += w;
        end = e2;
      }
      if (g1 > 0) {
        const int32_t g = static_cast<int32_t>(g1 - 1);
        const int32_t rest = group_size_[g] - touched_in_group;
        if (rest == 1) new_single += group_weight_[g] - touched_weight;
        const double old_single = group_size_[g] == 1 ? group_weight_[g] : 0.0;
        d_iso += new_single - old_single;
      } else {
        d_iso += new_single;  // undetected modes that become uniquely detected
      }
      k = end;
    }
    for (int32_t i : touched_) key_[i] = 0;
    return Finish(tests, d_det, d_iso);
  }

  /// Adds the coverage gain and combines the three terms.
  double Finish(const std::vector<int32_t>& tests, double d_det, double d_iso) {
    double d_cov = 0;
    cov_touched_.clear();
    const std::vector<double>& e = ev_->effectiveness();
    for (int32_t t : tests) {
      if (!m_.test_prognostic[t] || e[t] <= 0) continue;
      for (const int32_t* p = test_cov_modes_.begin(t); p != test_cov_modes_.end(t); ++p) {
        if (prod_[*p] == 1.0) cov_touched_.push_back(*p);
        prod_[*p] *= 1.0 - e[t];
      }
    }
    for (int32_t i : cov_touched_) {
      d_cov += m_.mode_weight[i] * miss_[i] * (1.0 - prod_[i]);
      prod_[i] = 1.0;
    }
    last_det_ = d_det;
    last_iso_ = d_iso;
    last_cov_ = d_cov;
    const double wsum = o_.weight_detection + o_.weight_isolation + o_.weight_coverage;
    return (o_.weight_detection * d_det + o_.weight_isolation * d_iso +
            o_.weight_coverage * d_cov) /
           wsum;
  }

  /// Recomputes groups, effective mask and coverage misses for `fitted`.
  void Rebuild(const std::vector<uint8_t>& fitted) {
    mask_ = EffectiveTestMask(m_, fitted, o_.sensors_as_tests);
    const int32_t words = sig_.full.words;
    const int32_t nm = m_.num_modes;
    group_.assign(nm, -1);
    group_size_.clear();
    group_weight_.clear();
    std::unordered_map<uint64_t, std::vector<int32_t>> buckets;
    buckets.reserve(static_cast<std::size_t>(nm));
    std::vector<int32_t> rep;
    std::vector<uint64_t> s(words), other(words);
    for (int32_t i = 0; i < nm; ++i) {
      const uint64_t* src = sig_.full.row(i);
      uint64_t h = 0x9E3779B97F4A7C15ULL;
      bool any = false;
      for (int32_t w = 0; w < words; ++w) {
        s[w] = src[w] & mask_[w];
        any |= s[w] != 0;
        h = (h ^ s[w]) * 0xBF58476D1CE4E5B9ULL;
        h ^= h >> 29;
      }
      if (!any) continue;
      auto& bucket = buckets[h];
      int32_t g = -1;
      for (int32_t cand : bucket) {
        const uint64_t* r = sig_.full.row(rep[cand]);
        bool eq = true;
        for (int32_t w = 0; w < words && eq; ++w) eq = (r[w] & mask_[w]) == s[w];
        if (eq) {
          g = cand;
          break;
        }
      }
      if (g < 0) {
        g = static_cast<int32_t>(rep.size());
        rep.push_back(i);
        group_size_.push_back(0);
        group_weight_.push_back(0.0);
        bucket.push_back(g);
      }
      group_[i] = g;
      ++group_size_[g];
      group_weight_[g] += m_.mode_weight[i];
    }
    const std::vector<uint64_t> prog = PrognosticMask(m_, mask_);
    const std::vector<double>& e = ev_->effectiveness();
    miss_.assign(nm, 1.0);
    for (int32_t i = 0; i < nm; ++i) {
      const uint64_t* c = ev_->cov().row(i);
      for (int32_t w = 0; w < words; ++w) {
        for (uint64_t x = c[w] & prog[w]; x; x &= x - 1) {
          miss_[i] *= 1.0 - e[w * 64 + std::countr_zero(x)];
        }
      }
    }
  }

  struct SplitItem {
    uint64_t group;
    uint64_t key;
    int32_t mode;
  };

  const CompiledModel& m_;
  const Signatures& sig_;
  const TradeOptions& o_;
  Evaluator* ev_;
  Csr test_modes_, test_cov_modes_, sensor_algs_;
  std::vector<uint64_t> mask_;
  std::vector<int32_t> group_, group_size_;
  std::vector<double> group_weight_, miss_, prod_;
  std::vector<uint64_t> key_;
  std::vector<int32_t> touched_, cov_touched_;
  std::vector<SplitItem> split_;
  std::vector<uint8_t> tmp_fitted_;
  std::vector<int32_t> move_tests_;
  std::vector<int32_t> group_count_, group_list_;
  std::vector<double> group_touch_weight_;
  double last_det_ = 0, last_iso_ = 0, last_cov_ = 0;
};

}  // namespace

TradePoint EvaluateFitted(const CompiledModel& model, const Signatures& sig,
                          const std::vector<uint8_t>& fitted, const TradeOptions& options) {
  Evaluator ev(model, sig, options);
  return ev.Evaluate(fitted);
}

TradeResult AnalyzeTrade(const CompiledModel& m, const TradeOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  const Signatures sig = ComputeSignatures(m);
  Evaluator ev(m, sig, options);
  const int32_t nt = m.num_tests();
  std::vector<int32_t> candidates, baseline;
  std::vector<uint8_t> base(nt, 0);
  for (int32_t t = 0; t < nt; ++t) {
    if (m.test_baseline[t]) {
      baseline.push_back(t);
      base[t] = 1;
    } else {
      candidates.push_back(t);
    }
  }
  TradeMethod method = options.method;
  if (method == TradeMethod::kAuto) {
    method = static_cast<int>(candidates.size()) <= options.max_exact_candidates
                 ? TradeMethod::kExact
                 : TradeMethod::kGreedy;
  }
  if (method == TradeMethod::kExact && candidates.size() > 24) {
    throw InputError(
        fmt::format("the exact trade study enumerates 2^n sets; {} candidates is "
                    "too many (at most 24): use the greedy method",
                    candidates.size()));
  }
  TradeResult r;
  r.method = method;
  r.candidates = candidates;
  r.baseline = baseline;
  r.none = ev.Evaluate(base);
  {
    std::vector<uint8_t> all(nt, 1);
    r.all = ev.Evaluate(all);
  }
  if (method == TradeMethod::kExact) {
    const std::size_t n = candidates.size();
    std::vector<TradePoint> feasible;
    std::vector<uint8_t> fitted = base;
    bool have_best = false;
    for (uint64_t subset = 0; subset < (uint64_t{1} << n); ++subset) {
      double cost = 0, weight = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const bool on = (subset >> j) & 1U;
        fitted[candidates[j]] = on ? 1 : 0;
        if (on) {
          cost += m.test_cost[candidates[j]];
          weight += m.test_weight_kg[candidates[j]];
        }
      }
      TradePoint p = ev.Evaluate(fitted);
      // Pareto front over all sets; the best set only among those within the budget.
      if (WithinBudget(options, cost, weight)) {
        // Ties: lower cost, then fewer items, then lexicographic selection.
        if (!have_best || p.objective > r.best.objective + 1e-12 ||
            (std::abs(p.objective - r.best.objective) <= 1e-12 &&
             (p.cost < r.best.cost - 1e-12 ||
              (std::abs(p.cost - r.best.cost) <= 1e-12 &&
               (p.selected.size() < r.best.selected.size() ||
                (p.selected.size() == r.best.selected.size() && p.selected < r.best.selected)))))) {
          r.best = p;
          have_best = true;
        }
      }
      feasible.push_back(std::move(p));
      if (feasible.size() > 4096) feasible = ParetoFront(std::move(feasible));
    }
    r.pareto = ParetoFront(std::move(feasible));
  } else {
    Greedy greedy(m, sig, options, &ev);
    TradeResult g = greedy.Run(base, options.lazy_greedy);
    r.best = std::move(g.best);
    r.greedy_path = std::move(g.greedy_path);
    r.pareto = ParetoFront(r.greedy_path);
  }
  r.evaluations = ev.evaluations();
  return r;
}

}  // namespace emaphm::design
