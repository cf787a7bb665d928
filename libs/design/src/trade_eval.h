#pragma once
// The trade study's objective (trade_eval.cc), shared by the exact and the greedy search.
#include <cstdint>
#include <utility>
#include <vector>

#include "emaphm/design/analyses.h"

namespace emaphm::design::detail {

/// Evaluates fitted sets: J = (wd D + wi I + wc C) / (wd + wi + wc) with D the rate-weighted
/// detection, I the weight of modes isolated to one mode, C the weighted prognostic coverage;
/// minus w_fa FA, FA the sum of the effective tests' false-alarm probabilities.
class Evaluator {
 public:
  Evaluator(const CompiledModel& m, const Signatures& sig, const TradeOptions& o);

  /// Full evaluation of one fitted set (per test flags); counted in evaluations().
  [[nodiscard]] TradePoint Evaluate(const std::vector<uint8_t>& fitted);
  [[nodiscard]] double Objective(const TradePoint& p) const;
  /// The objective weighting of changes in detection, isolation and coverage.
  [[nodiscard]] double Weighted(double d_det, double d_iso, double d_cov) const;

  [[nodiscard]] int64_t evaluations() const { return evaluations_; }
  /// Coverage sets over every prognostic test (no mask).
  [[nodiscard]] const BitMatrix& cov() const { return cov_; }
  [[nodiscard]] const std::vector<double>& effectiveness() const { return e_; }

 private:
  /// Weight of the detected modes whose masked signature no other mode shares.
  [[nodiscard]] double IsolatedWeight(int32_t words);

  const CompiledModel& m_;
  const Signatures& sig_;
  const TradeOptions& o_;
  std::vector<double> e_;
  BitMatrix cov_;
  std::vector<std::pair<uint64_t, int32_t>> keys_;
  std::vector<uint64_t> scratch_;
  int64_t evaluations_ = 0;
};

/// Writes src & mask (`words` words) to dst; returns a hash of dst, and in *any whether a bit
/// is set.
inline uint64_t MaskAndHash(const uint64_t* src, const uint64_t* mask, int32_t words, uint64_t* dst,
                            bool* any) {
  uint64_t h = 0x9E3779B97F4A7C15ULL;
  *any = false;
  for (int32_t w = 0; w < words; ++w) {
    dst[w] = src[w] & mask[w];
    *any |= dst[w] != 0;
    h = (h ^ dst[w]) * 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 29;
  }
  return h;
}

/// True if cost and weight fit the budgets (0 = unlimited), with a relative tolerance of 1e-9.
[[nodiscard]] bool WithinBudget(const TradeOptions& o, double cost, double weight);

/// Non-dominated points: increasing cost with strictly increasing isolation.
[[nodiscard]] std::vector<TradePoint> ParetoFront(std::vector<TradePoint> points);

/// Greedy forward selection from `fitted` (trade_greedy.cc): best set and the path to it.
struct GreedyResult {
  TradePoint best;
  std::vector<TradePoint> path;
};
[[nodiscard]] GreedyResult RunGreedy(const CompiledModel& m, const Signatures& sig,
                                     const TradeOptions& o, Evaluator* ev,
                                     std::vector<uint8_t> fitted);

}  // namespace emaphm::design::detail
