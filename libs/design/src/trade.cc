// The sensor/algorithm trade study (docs/design-model.md, "Trade study"): options, the exact
// search and the entry point; the objective is in trade_eval.cc, the greedy search in
// trade_greedy.cc.
#include <fmt/format.h>

#include <cmath>

#include "trade_eval.h"

namespace emaphm::design {

TradeOptions TradeOptions::FromModel(const ModelSettings& s) {
  TradeOptions o;
  o.budget_cost = s.budget_cost;
  o.budget_weight_kg = s.budget_weight_kg;
  o.weight_detection = s.weight_detection;
  o.weight_isolation = s.weight_isolation;
  o.weight_coverage = s.weight_coverage;
  o.weight_false_alarm = s.weight_false_alarm;
  o.required_lead_time_h = s.required_lead_time_h;
  return o;
}

bool TradeOptions::IsValid(std::string* error) const {
  if (!(budget_cost >= 0) || !(budget_weight_kg >= 0)) {
    *error = "budgets must be >= 0 (0 = unlimited)";
    return false;
  }
  if (!(weight_false_alarm >= 0)) {
    if (error != nullptr) *error = "the false-alarm weight must be >= 0";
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

using detail::Evaluator;

/// Better set within the budget: higher objective; ties: lower cost, fewer items, then the
/// lexicographically smaller selection.
bool Better(const TradePoint& p, const TradePoint& best) {
  if (p.objective > best.objective + 1e-12) return true;
  if (std::abs(p.objective - best.objective) > 1e-12) return false;
  if (p.cost < best.cost - 1e-12) return true;
  if (std::abs(p.cost - best.cost) > 1e-12) return false;
  return p.selected.size() < best.selected.size() ||
         (p.selected.size() == best.selected.size() && p.selected < best.selected);
}

/// Enumerates all 2^n candidate sets on top of `base`: the best within the budget and the
/// Pareto front over all of them.
void ExactSearch(const CompiledModel& m, const TradeOptions& options, Evaluator* ev,
                 const std::vector<int32_t>& candidates, const std::vector<uint8_t>& base,
                 TradeResult* r) {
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
    TradePoint p = ev->Evaluate(fitted);
    // Pareto front over all sets; the best set only among those within the budget.
    if (detail::WithinBudget(options, cost, weight) && (!have_best || Better(p, r->best))) {
      r->best = p;
      have_best = true;
    }
    feasible.push_back(std::move(p));
    if (feasible.size() > 4096) feasible = detail::ParetoFront(std::move(feasible));
  }
  r->pareto = detail::ParetoFront(std::move(feasible));
}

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
  TradeResult r;
  std::vector<uint8_t> base(nt, 0);
  for (int32_t t = 0; t < nt; ++t) {
    if (m.test_baseline[t]) {
      r.baseline.push_back(t);
      base[t] = 1;
    } else {
      r.candidates.push_back(t);
    }
  }
  r.method = options.method;
  if (r.method == TradeMethod::kAuto) {
    r.method = static_cast<int>(r.candidates.size()) <= options.max_exact_candidates
                   ? TradeMethod::kExact
                   : TradeMethod::kGreedy;
  }
  if (r.method == TradeMethod::kExact && r.candidates.size() > 24) {
    throw InputError(
        fmt::format("the exact trade study enumerates 2^n sets; {} candidates is "
                    "too many (at most 24): use the greedy method",
                    r.candidates.size()));
  }
  r.none = ev.Evaluate(base);
  r.all = ev.Evaluate(std::vector<uint8_t>(nt, 1));
  if (r.method == TradeMethod::kExact) {
    ExactSearch(m, options, &ev, r.candidates, base, &r);
  } else {
    detail::GreedyResult g = detail::RunGreedy(m, sig, options, &ev, base);
    r.best = std::move(g.best);
    r.greedy_path = std::move(g.path);
    r.pareto = detail::ParetoFront(r.greedy_path);
  }
  r.evaluations = ev.evaluations();
  return r;
}

}  // namespace emaphm::design
