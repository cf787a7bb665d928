// The trade study's objective: full evaluation of a fitted set, budgets, Pareto front.
#include "trade_eval.h"

#include <algorithm>
#include <bit>

#include "prognostic_sets.h"

namespace emaphm::design::detail {

Evaluator::Evaluator(const CompiledModel& m, const Signatures& sig, const TradeOptions& o)
    : m_(m), sig_(sig), o_(o), e_(PrognosticEffectiveness(m, o.required_lead_time_h)) {
  std::vector<uint64_t> all(static_cast<std::size_t>((m.num_tests() + 63) / 64), ~uint64_t{0});
  cov_ = CoverageSets(m, sig, PrognosticMask(m, all));
}

TradePoint Evaluator::Evaluate(const std::vector<uint8_t>& fitted) {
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
    bool any = false;
    const uint64_t h = MaskAndHash(s, mask.data(), words, d, &any);
    keys_[i] = {any ? h : 0, i};
    if (any) p.detection += m_.mode_weight[i];
    double miss = 1.0;
    const uint64_t* c = cov_.row(i);
    for (int32_t w = 0; w < words; ++w) {
      for (uint64_t x = c[w] & prog[w]; x; x &= x - 1) {
        miss *= 1.0 - e_[w * 64 + std::countr_zero(x)];
      }
    }
    p.coverage += m_.mode_weight[i] * (1.0 - miss);
  }
  p.isolation = IsolatedWeight(words);
  for (int32_t t = 0; t < m_.num_tests(); ++t) {
    if ((mask[t >> 6] >> (t & 63)) & 1U) p.false_alarm += m_.test_pfa[t];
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

double Evaluator::IsolatedWeight(int32_t words) {
  // Isolated = detected and no other mode with the same masked signature (keys_ hash them).
  std::sort(keys_.begin(), keys_.end());
  auto same = [&](int32_t a, int32_t b) {
    const uint64_t* x = scratch_.data() + static_cast<std::size_t>(a) * words;
    const uint64_t* y = scratch_.data() + static_cast<std::size_t>(b) * words;
    return std::equal(x, x + words, y);
  };
  double isolation = 0.0;
  for (std::size_t k = 0; k < keys_.size();) {
    std::size_t end = k + 1;
    while (end < keys_.size() && keys_[end].first == keys_[k].first) ++end;
    if (keys_[k].first != 0) {
      for (std::size_t a = k; a < end; ++a) {
        bool unique = true;
        for (std::size_t b = k; b < end && unique; ++b) {
          if (a != b && same(keys_[a].second, keys_[b].second)) unique = false;
        }
        if (unique) isolation += m_.mode_weight[keys_[a].second];
      }
    }
    k = end;
  }
  return isolation;
}

double Evaluator::Weighted(double d_det, double d_iso, double d_cov) const {
  const double wsum = o_.weight_detection + o_.weight_isolation + o_.weight_coverage;
  return (o_.weight_detection * d_det + o_.weight_isolation * d_iso + o_.weight_coverage * d_cov) /
         wsum;
}

double Evaluator::Objective(const TradePoint& p) const {
  return Weighted(p.detection, p.isolation, p.coverage) - o_.weight_false_alarm * p.false_alarm;
}

bool WithinBudget(const TradeOptions& o, double cost, double weight) {
  const double tol = 1e-9;
  if (o.budget_cost > 0 && cost > o.budget_cost * (1 + tol)) return false;
  if (o.budget_weight_kg > 0 && weight > o.budget_weight_kg * (1 + tol)) return false;
  return true;
}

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

}  // namespace emaphm::design::detail
