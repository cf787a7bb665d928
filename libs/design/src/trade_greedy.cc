// Greedy forward selection for the trade study, with gains computed incrementally
// (docs/design-model.md, "Trade study"): GroupIndex keeps the ambiguity groups of the current
// tests, CoverageIndex the coverage misses, and Greedy chooses the moves.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "prognostic_sets.h"
#include "trade_eval.h"

namespace emaphm::design::detail {

namespace {

constexpr double kMinGain = 1e-12;

/// Inverted index: test -> modes whose row of `sets` contains it.
Csr TestToModes(const CompiledModel& m, const BitMatrix& sets) {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const uint64_t* s = sets.row(i);
    for (int32_t w = 0; w < sets.words; ++w) {
      for (uint64_t x = s[w]; x; x &= x - 1) pairs.emplace_back(w * 64 + std::countr_zero(x), i);
    }
  }
  return Csr::FromPairs(m.num_tests(), std::move(pairs));
}

/// The ambiguity groups of the modes under the current effective tests, and what making more
/// tests effective changes: the detected weight and the weight of single-mode groups. A new
/// test splits each group it touches into the members it reaches and the rest, so a gain needs
/// only the touched modes.
class GroupIndex {
 public:
  GroupIndex(const CompiledModel& m, const Signatures& sig)
      : m_(m), sig_(sig), test_modes_(TestToModes(m, sig.full)) {
    key_.assign(m.num_modes, 0);
    group_count_.assign(m.num_modes + 1, 0);
    group_touch_weight_.assign(m.num_modes + 1, 0.0);
  }

  /// Groups the modes by their full signatures masked with `mask` (undetected: group -1).
  void Rebuild(const std::vector<uint64_t>& mask) {
    const int32_t words = sig_.full.words;
    const int32_t nm = m_.num_modes;
    group_.assign(nm, -1);
    group_size_.clear();
    group_weight_.clear();
    std::unordered_map<uint64_t, std::vector<int32_t>> buckets;
    buckets.reserve(static_cast<std::size_t>(nm));
    std::vector<int32_t> rep;
    std::vector<uint64_t> s(words);
    for (int32_t i = 0; i < nm; ++i) {
      bool any = false;
      const uint64_t h = MaskAndHash(sig_.full.row(i), mask.data(), words, s.data(), &any);
      if (!any) continue;
      auto& bucket = buckets[h];
      int32_t g = -1;
      for (int32_t cand : bucket) {
        const uint64_t* r = sig_.full.row(rep[cand]);
        bool eq = true;
        for (int32_t w = 0; w < words && eq; ++w) eq = (r[w] & mask[w]) == s[w];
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
  }

  /// Changes in detected and isolated weight if `tests` (not empty) became effective too.
  void Gain(const std::vector<int32_t>& tests, double* d_det, double* d_iso) {
    *d_det = 0;
    *d_iso = 0;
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
      SplitByOne(d_det, d_iso);
    } else {
      SplitByKeys(d_det, d_iso);
    }
    for (int32_t i : touched_) key_[i] = 0;
  }

 private:
  /// One new test: each touched group splits into (touched, rest); counts per group.
  void SplitByOne(double* d_det, double* d_iso) {
    group_list_.clear();
    for (int32_t i : touched_) {
      const int32_t g1 = group_[i] + 1;
      if (group_count_[g1]++ == 0) group_list_.push_back(g1);
      group_touch_weight_[g1] += m_.mode_weight[i];
      if (g1 == 0) *d_det += m_.mode_weight[i];
    }
    for (int32_t g1 : group_list_) {
      const int32_t cnt = group_count_[g1];
      const double tw = group_touch_weight_[g1];
      double new_single = cnt == 1 ? tw : 0.0;
      if (g1 > 0) {
        const int32_t g = g1 - 1;
        if (group_size_[g] - cnt == 1) new_single += group_weight_[g] - tw;
        *d_iso += new_single - (group_size_[g] == 1 ? group_weight_[g] : 0.0);
      } else {
        *d_iso += new_single;
      }
      group_count_[g1] = 0;
      group_touch_weight_[g1] = 0.0;
    }
  }

  /// Several new tests: every touched group splits by the key (which of the tests reach the
  /// mode); sizes and weights per (group, key).
  void SplitByKeys(double* d_det, double* d_iso) {
    split_.clear();
    for (int32_t i : touched_) {
      if (group_[i] < 0) *d_det += m_.mode_weight[i];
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
        *d_iso += new_single - old_single;
      } else {
        *d_iso += new_single;  // undetected modes that become uniquely detected
      }
      k = end;
    }
  }

  struct SplitItem {
    uint64_t group;
    uint64_t key;
    int32_t mode;
  };

  const CompiledModel& m_;
  const Signatures& sig_;
  Csr test_modes_;
  std::vector<int32_t> group_, group_size_;
  std::vector<double> group_weight_;
  std::vector<uint64_t> key_;
  std::vector<int32_t> touched_;
  std::vector<SplitItem> split_;
  std::vector<int32_t> group_count_, group_list_;
  std::vector<double> group_touch_weight_;
};

/// Coverage misses prod_p (1 - e_p) of every mode under the current effective prognostic
/// tests, and the coverage gain of more tests.
class CoverageIndex {
 public:
  CoverageIndex(const CompiledModel& m, const Evaluator& ev)
      : m_(m), ev_(ev), test_cov_modes_(TestToModes(m, ev.cov())) {
    prod_.assign(m.num_modes, 1.0);
  }

  void Rebuild(const std::vector<uint64_t>& prog_mask) {
    const std::vector<double>& e = ev_.effectiveness();
    const BitMatrix& cov = ev_.cov();
    miss_.assign(m_.num_modes, 1.0);
    for (int32_t i = 0; i < m_.num_modes; ++i) {
      const uint64_t* c = cov.row(i);
      for (int32_t w = 0; w < cov.words; ++w) {
        for (uint64_t x = c[w] & prog_mask[w]; x; x &= x - 1) {
          miss_[i] *= 1.0 - e[w * 64 + std::countr_zero(x)];
        }
      }
    }
  }

  /// Weighted coverage increase if `tests` became effective too.
  double Gain(const std::vector<int32_t>& tests) {
    double d_cov = 0;
    touched_.clear();
    const std::vector<double>& e = ev_.effectiveness();
    for (int32_t t : tests) {
      if (!m_.test_prognostic[t] || e[t] <= 0) continue;
      for (const int32_t* p = test_cov_modes_.begin(t); p != test_cov_modes_.end(t); ++p) {
        if (prod_[*p] == 1.0) touched_.push_back(*p);
        prod_[*p] *= 1.0 - e[t];
      }
    }
    for (int32_t i : touched_) {
      d_cov += m_.mode_weight[i] * miss_[i] * (1.0 - prod_[i]);
      prod_[i] = 1.0;
    }
    return d_cov;
  }

 private:
  const CompiledModel& m_;
  const Evaluator& ev_;
  Csr test_cov_modes_;
  std::vector<double> miss_, prod_;
  std::vector<int32_t> touched_;
};

/// Forward selection by objective gain per unit cost. A move is a candidate plus the sensors
/// it needs that are not fitted yet. With o.lazy_greedy, stale gains wait in a max-heap and
/// only the top is re-evaluated (CELF).
class Greedy {
 public:
  Greedy(const CompiledModel& m, const Signatures& sig, const TradeOptions& o, Evaluator* ev)
      : m_(m),
        o_(o),
        ev_(ev),
        groups_(m, sig),
        coverage_(m, *ev),
        sensor_algs_(m.algorithm_sensors.Transposed(m.num_sensors)) {}

  GreedyResult Run(std::vector<uint8_t> fitted) {
    GreedyResult r;
    Rebuild(fitted);
    TradePoint current = ev_->Evaluate(fitted);
    r.path.push_back(current);
    for (int32_t c = 0; c < m_.num_tests(); ++c) {
      if (!fitted[c]) heap_.push_back({kInf, kInf, c, -1});
    }
    std::make_heap(heap_.begin(), heap_.end(), Less);
    for (int32_t step = 0;; ++step) {
      const int32_t chosen =
          o_.lazy_greedy ? SelectLazy(fitted, current, step) : SelectPlain(fitted, current, step);
      if (chosen < 0) break;
      Apply(chosen, &fitted, &current);
      Rebuild(fitted);
      r.path.push_back(current);
    }
    // The incremental bookkeeping must agree with a full evaluation of the final set.
    const TradePoint check = ev_->Evaluate(fitted);
    EMAPHM_CHECK(
        std::abs(check.objective - current.objective) < 1e-9 && check.selected == current.selected,
        "greedy incremental objective disagrees with the full evaluation");
    r.best = check;
    r.path.back() = check;
    return r;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Entry {
    double ratio, gain;
    int32_t c;
    int32_t stamp;  ///< the step the gain was computed at (-1: never)
  };
  static bool Less(const Entry& a, const Entry& b) {
    if (a.ratio != b.ratio) return a.ratio < b.ratio;
    if (a.gain != b.gain) return a.gain < b.gain;
    return a.c > b.c;
  }

  /// Pops stale entries, re-scores them and pushes them back until a fresh one is on top.
  int32_t SelectLazy(const std::vector<uint8_t>& fitted, const TradePoint& current, int32_t step) {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), Less);
      const Entry e = heap_.back();
      heap_.pop_back();
      if (fitted[e.c]) continue;
      if (e.stamp == step) return e.gain > kMinGain ? e.c : -1;
      double ratio = 0, gain = 0;
      if (!Score(fitted, current, e.c, &ratio, &gain)) continue;  // over budget
      heap_.push_back({ratio, gain, e.c, step});
      std::push_heap(heap_.begin(), heap_.end(), Less);
    }
    return -1;
  }

  /// Scores every candidate.
  int32_t SelectPlain(const std::vector<uint8_t>& fitted, const TradePoint& current, int32_t step) {
    Entry best{0, 0, -1, step};
    for (int32_t c = 0; c < m_.num_tests(); ++c) {
      if (fitted[c]) continue;
      double ratio = 0, gain = 0;
      if (!Score(fitted, current, c, &ratio, &gain) || !(gain > kMinGain)) continue;
      const Entry e{ratio, gain, c, step};
      if (best.c < 0 || Less(best, e)) best = e;
    }
    return best.c;
  }

  /// Fits the chosen move and updates the current point incrementally.
  void Apply(int32_t chosen, std::vector<uint8_t>* fitted, TradePoint* current) {
    // Re-score the chosen move to get its gain components.
    double ratio = 0, gain = 0;
    EMAPHM_CHECK(Score(*fitted, *current, chosen, &ratio, &gain), "chosen move lost");
    current->detection += last_det_;
    current->isolation += last_iso_;
    current->coverage += last_cov_;
    current->false_alarm += last_fa_;
    for (int32_t t : move_) {
      current->cost += m_.test_cost[t];
      current->weight_kg += m_.test_weight_kg[t];
      current->selected.push_back(t);
    }
    std::sort(current->selected.begin(), current->selected.end());
    current->objective = ev_->Objective(*current);
    for (int32_t t : move_) {
      (*fitted)[t] = 1;
      // Algorithms needing a newly fitted sensor got cheaper: re-evaluate them.
      if (o_.lazy_greedy && t < m_.num_sensors) {
        for (const int32_t* p = sensor_algs_.begin(t); p != sensor_algs_.end(t); ++p) {
          const int32_t a = m_.num_sensors + *p;
          if (!(*fitted)[a]) {
            heap_.push_back({kInf, kInf, a, -1});
            std::push_heap(heap_.begin(), heap_.end(), Less);
          }
        }
      }
    }
  }

  /// The move for candidate c: c plus any sensor it needs that is not fitted yet.
  void Move(const std::vector<uint8_t>& fitted, int32_t c) {
    move_.assign(1, c);
    if (c >= m_.num_sensors) {
      const int32_t a = c - m_.num_sensors;
      for (const int32_t* p = m_.algorithm_sensors.begin(a); p != m_.algorithm_sensors.end(a);
           ++p) {
        if (!fitted[*p]) move_.push_back(*p);
      }
    }
  }

  /// Gain and gain per cost of candidate c's move (left in move_); false if over the budget.
  bool Score(const std::vector<uint8_t>& fitted, const TradePoint& current, int32_t c,
             double* ratio, double* gain) {
    Move(fitted, c);
    double cost = 0, weight = 0;
    for (int32_t t : move_) {
      cost += m_.test_cost[t];
      weight += m_.test_weight_kg[t];
    }
    if (!WithinBudget(o_, current.cost + cost, current.weight_kg + weight)) return false;
    NewTests(fitted);
    *gain = Gain(move_tests_);
    // Free moves first (largest gain), then the best gain per unit cost.
    *ratio = cost > 0 ? *gain / cost : (*gain > kMinGain ? kInf : 0.0);
    return true;
  }

  /// Tests that become effective when move_ is fitted on top of `fitted` (into move_tests_).
  void NewTests(const std::vector<uint8_t>& fitted) {
    std::vector<int32_t>& out = move_tests_;
    out.clear();
    std::vector<uint8_t>& f = tmp_fitted_;
    f = fitted;
    for (int32_t t : move_) f[t] = 1;
    for (int32_t t : move_) {
      if (t < m_.num_sensors) {
        if (o_.sensors_as_tests) out.push_back(t);
        // Algorithms already fitted that this sensor enables.
        for (const int32_t* p = sensor_algs_.begin(t); p != sensor_algs_.end(t); ++p) {
          if (Enabled(f, *p) && !Effective(*p) &&
              std::find(out.begin(), out.end(), m_.num_sensors + *p) == out.end()) {
            out.push_back(m_.num_sensors + *p);
          }
        }
      } else if (Enabled(f, t - m_.num_sensors) &&
                 std::find(out.begin(), out.end(), t) == out.end()) {
        out.push_back(t);
      }
    }
  }

  /// Algorithm a and all its sensors are fitted in f.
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

  /// Objective increase when `tests` become effective; keeps the three components.
  double Gain(const std::vector<int32_t>& tests) {
    if (tests.empty()) {
      last_det_ = last_iso_ = last_cov_ = last_fa_ = 0.0;
      return 0.0;
    }
    groups_.Gain(tests, &last_det_, &last_iso_);
    last_cov_ = coverage_.Gain(tests);
    last_fa_ = 0.0;
    for (const int32_t t : tests) last_fa_ += m_.test_pfa[t];
    return ev_->Weighted(last_det_, last_iso_, last_cov_) - o_.weight_false_alarm * last_fa_;
  }

  /// Recomputes the effective mask, the groups and the coverage misses for `fitted`.
  void Rebuild(const std::vector<uint8_t>& fitted) {
    mask_ = EffectiveTestMask(m_, fitted, o_.sensors_as_tests);
    groups_.Rebuild(mask_);
    coverage_.Rebuild(PrognosticMask(m_, mask_));
  }

  const CompiledModel& m_;
  const TradeOptions& o_;
  Evaluator* ev_;
  GroupIndex groups_;
  CoverageIndex coverage_;
  Csr sensor_algs_;
  std::vector<uint64_t> mask_;
  std::vector<Entry> heap_;
  std::vector<int32_t> move_, move_tests_;
  std::vector<uint8_t> tmp_fitted_;
  double last_det_ = 0, last_iso_ = 0, last_cov_ = 0, last_fa_ = 0;
};

}  // namespace

GreedyResult RunGreedy(const CompiledModel& m, const Signatures& sig, const TradeOptions& o,
                       Evaluator* ev, std::vector<uint8_t> fitted) {
  return Greedy(m, sig, o, ev).Run(std::move(fitted));
}

}  // namespace emaphm::design::detail
