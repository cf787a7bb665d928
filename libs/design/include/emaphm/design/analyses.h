#pragma once
// PHM design analyses: free functions over a CompiledModel, each with an options struct
// (defaults, FromModel(), IsValid()) and a plain result struct. Definitions, formulas and
// complexities are in docs/design-model.md. Indices in results are CompiledModel indices
// (failure mode = causal node index; tests: sensors then algorithms).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/design/compiled_model.h"

namespace emaphm::design {

// ---------------------------------------------------------------------------------------------
// Criticality (MIL-STD-1629A task 102)

struct CriticalityOptions {
  double operating_time_h = 1.0;  ///< t in Cm = beta * alpha * lambda_p * t
  OccurrenceMethod method = OccurrenceMethod::kRateLimits;
  std::vector<OccurrenceLevel> levels;        ///< empty = the method's default levels
  std::vector<std::vector<RiskRegion>> risk;  ///< [severity-1][level]; empty = default matrix

  static CriticalityOptions FromModel(const ModelSettings& s);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Default occurrence levels: rate limits A >= 100, B >= 10, C >= 1, D >= 0.1, E >= 0 failures
/// per 10^6 h; MIL-STD-1629A shares A >= 0.2, B >= 0.1, C >= 0.01, D >= 0.001, E >= 0.
[[nodiscard]] std::vector<OccurrenceLevel> DefaultLevels(OccurrenceMethod method);
/// Default risk matrix for 5 levels (rows severity 1..4, columns A..E).
[[nodiscard]] std::vector<std::vector<RiskRegion>> DefaultRiskMatrix(std::size_t levels);

struct ModeCriticality {
  double mode_rate = 0.0;    ///< alpha * lambda_p [per 10^6 h] (Weibull: equivalent rate)
  double hazard = 0.0;       ///< H(t) over the operating time
  double probability = 0.0;  ///< P = 1 - exp(-H(t))
  double share = 0.0;        ///< P / P_total, P_total = 1 - prod(1 - P_j)
  double cm = 0.0;           ///< beta * 1e6 * H(t)  (= beta alpha lambda_p t for exponential)
  int level = 0;             ///< index into levels (0 = most frequent)
  RiskRegion region = RiskRegion::kLow;
};

struct CriticalityResult {
  double operating_time_h = 0.0;
  OccurrenceMethod method = OccurrenceMethod::kRateLimits;
  std::vector<OccurrenceLevel> levels;
  std::vector<std::vector<RiskRegion>> risk;
  std::vector<ModeCriticality> modes;                    ///< by mode index
  std::vector<std::vector<std::vector<int32_t>>> cells;  ///< [severity-1][level] -> modes
  /// Item criticality Cr[block][severity-1] = sum of Cm of the block's modes of that severity.
  std::vector<std::array<double, 4>> item;
  std::vector<int32_t> high_risk;    ///< high-region modes, by decreasing Cm
  std::vector<int32_t> medium_risk;  ///< medium-region modes, by decreasing Cm
};

[[nodiscard]] CriticalityResult AnalyzeCriticality(const CompiledModel& model,
                                                   const CriticalityOptions& options);

// ---------------------------------------------------------------------------------------------
// Reliability

struct ReliabilityOptions {
  std::vector<double> times_h;    ///< time grid [h], increasing, >= 0
  std::size_t max_paths = 20000;  ///< fault paths enumerated at most (total is always counted)

  /// Grid 0, H/steps, ..., H from the model's horizon and steps.
  static ReliabilityOptions FromModel(const ModelSettings& s);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// A maximal chain of mode -> mode causes from a root mode (no causes) to a leaf.
struct FaultPath {
  std::vector<int32_t> modes;
  int32_t root_block = -1;
  std::vector<double> reliability;  ///< R_path(t) = prod_i R_i(t) on the time grid
};

struct ReliabilityResult {
  std::vector<double> times_h;
  /// R_i(t_k) = exp(-H_i(t_k)) at mode_reliability[i * times + k].
  std::vector<double> mode_reliability;
  std::vector<FaultPath> paths;  ///< grouped by root block (block order), then DFS order
  uint64_t total_paths = 0;      ///< number of maximal paths (saturates at 2^63)
  bool paths_truncated = false;
  std::vector<double> system;   ///< R_sys(t) = prod over all modes R_i(t) (series system)
  std::vector<double> sensors;  ///< PHM sensor hardware: prod_s exp(-lambda_s 1e-6 t)
  [[nodiscard]] double mode(int32_t i, std::size_t k) const {
    return mode_reliability[static_cast<std::size_t>(i) * times_h.size() + k];
  }
};

[[nodiscard]] ReliabilityResult AnalyzeReliability(const CompiledModel& model,
                                                   const ReliabilityOptions& options);

/// Cumulative hazard H_i(t) of mode i at t hours (see Lifetime).
[[nodiscard]] double ModeHazard(const CompiledModel& model, int32_t mode, double t_h);

// ---------------------------------------------------------------------------------------------
// Reachability

struct ReachabilityOptions {
  std::string target;  ///< id of a block, failure mode, symptom or effect
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct ReachSet {
  std::vector<int32_t> modes, symptoms, effects;  ///< indices within each kind
  std::vector<int32_t> sensors, algorithms, tasks, blocks;
};

struct ReachabilityResult {
  std::string target;
  EntityKind target_kind = EntityKind::kBlock;
  ReachSet at_target;   ///< the target's own nodes and what is attached to them directly
  ReachSet upstream;    ///< causes of the target (and tests/tasks attached to them)
  ReachSet downstream;  ///< consequences of the target (and tests/tasks attached to them)
};

/// Throws InputError if the target is unknown or not a block/mode/symptom/effect.
[[nodiscard]] ReachabilityResult AnalyzeReachability(const CompiledModel& model,
                                                     const ReachabilityOptions& options);

// ---------------------------------------------------------------------------------------------
// Signatures (shared by diagnosability, coverage and trade)

/// Row-major bit matrix: rows x words 64-bit words.
struct BitMatrix {
  int32_t rows = 0;
  int32_t words = 0;
  std::vector<uint64_t> bits;
  BitMatrix() = default;
  BitMatrix(int32_t r, int32_t ncols)
      : rows(r),
        words((ncols + 63) / 64),
        bits(static_cast<std::size_t>(r) * static_cast<std::size_t>((ncols + 63) / 64), 0) {}
  [[nodiscard]] uint64_t* row(int32_t r) {
    return bits.data() + static_cast<std::size_t>(r) * words;
  }
  [[nodiscard]] const uint64_t* row(int32_t r) const {
    return bits.data() + static_cast<std::size_t>(r) * words;
  }
  [[nodiscard]] bool test(int32_t r, int32_t c) const { return (row(r)[c >> 6] >> (c & 63)) & 1U; }
  void set(int32_t r, int32_t c) { row(r)[c >> 6] |= uint64_t{1} << (c & 63); }
};

/// Per-mode test signatures over all tests (no availability mask applied).
///  local[m]: tests firing on m itself or on symptoms/effects reachable from m without passing
///            through another failure mode;
///  full[m]:  local[m] united with full[c] of every mode c that m causes.
struct Signatures {
  BitMatrix local;
  BitMatrix full;
};
[[nodiscard]] Signatures ComputeSignatures(const CompiledModel& model);

/// Which tests are effective when `fitted[t]` says what is installed (empty = everything):
/// a sensor test needs its sensor (and sensors_as_tests); an algorithm needs itself and all its
/// sensors.
[[nodiscard]] std::vector<uint64_t> EffectiveTestMask(const CompiledModel& model,
                                                      const std::vector<uint8_t>& fitted,
                                                      bool sensors_as_tests);

// ---------------------------------------------------------------------------------------------
// Diagnosability

struct DiagnosabilityOptions {
  bool sensors_as_tests = true;  ///< a fitted sensor's own threshold check counts as a test
  std::vector<uint8_t> fitted;   ///< per test; empty = all sensors and algorithms fitted
  bool suggest_splits = true;
  int64_t split_search_budget = 50'000'000;  ///< node visits allowed for split suggestions
  [[nodiscard]] bool IsValid(const CompiledModel& model, std::string* error) const;
};

struct AmbiguityGroup {
  std::vector<int32_t> modes;
  std::vector<int32_t> tests;  ///< the shared signature
  int32_t lru_count = 0;       ///< distinct LRUs of the members
  double weight = 0.0;         ///< sum of the members' rate weights
  /// Suggested new test: a causal node reached by some members but not all (-1 if none
  /// searched); split_count members reach it.
  int32_t split_node = -1;
  int32_t split_count = 0;
};

struct DiagnosabilityResult {
  int32_t tests_used = 0;
  Signatures signatures;
  std::vector<uint64_t> mask;          ///< effective tests
  std::vector<int32_t> mode_group;     ///< index into groups, -1 if undetected
  std::vector<AmbiguityGroup> groups;  ///< ordered by first member
  std::vector<int32_t> undetected;
  double detection = 0, detection_weighted = 0;
  double detection_expected_weighted = 0;  ///< sum w_m (1 - prod_{t in sig} (1 - pd_t))
  /// isolation_*[k-1]: fraction of modes detected and isolated to at most k modes / LRUs.
  std::array<double, 3> isolation_mode{}, isolation_mode_weighted{};
  std::array<double, 3> isolation_lru{}, isolation_lru_weighted{};
  bool split_search_truncated = false;
};

[[nodiscard]] DiagnosabilityResult AnalyzeDiagnosability(const CompiledModel& model,
                                                         const DiagnosabilityOptions& options);

// ---------------------------------------------------------------------------------------------
// Prognostic coverage

enum class CoverageCondition { kOk = 0, kWarning = 1, kAlarm = 2 };
constexpr auto EnumNames(CoverageCondition) {
  using C = CoverageCondition;
  return std::array{EnumEntry{C::kOk, "ok"}, EnumEntry{C::kWarning, "warning"},
                    EnumEntry{C::kAlarm, "alarm"}};
}

struct CoverageOptions {
  double required_lead_time_h = 100.0;
  double critical_ok = 0.9, critical_warning = 0.5;
  double other_ok = 0.5, other_warning = 0.2;
  std::vector<uint8_t> fitted;  ///< per test; empty = all fitted
  static CoverageOptions FromModel(const ModelSettings& s);
  [[nodiscard]] bool IsValid(const CompiledModel& model, std::string* error) const;
};

struct ModeCoverage {
  double coverage = 0.0;            ///< 1 - prod_p (1 - pd_p min(1, L_p / L_req))
  std::vector<int32_t> algorithms;  ///< covering prognostic tests
  CoverageCondition condition = CoverageCondition::kOk;
  RiskRegion region = RiskRegion::kLow;
  std::string area;  ///< "sc", "fc" or "-"
};

struct CoverageResult {
  std::vector<ModeCoverage> modes;
  std::vector<int32_t> by_coverage;  ///< modes sorted by increasing coverage (ties: id)
  /// counts[area][condition], areas in order sc, fc, -.
  std::array<std::array<int32_t, 3>, 3> counts{};
  double mean_weighted = 0.0;  ///< sum w_m coverage_m
  /// The criticality matrix the classification used (third view): levels, regions, cells.
  std::vector<OccurrenceLevel> levels;
  std::vector<std::vector<RiskRegion>> risk;
  std::vector<std::vector<std::vector<int32_t>>> cells;
};

/// Uses the criticality result for each mode's risk region (alarm only in medium/high).
[[nodiscard]] CoverageResult AnalyzeCoverage(const CompiledModel& model,
                                             const CriticalityResult& criticality,
                                             const CoverageOptions& options);

// ---------------------------------------------------------------------------------------------
// Trade study

enum class TradeMethod { kAuto, kGreedy, kExact };
constexpr auto EnumNames(TradeMethod) {
  using M = TradeMethod;
  return std::array{EnumEntry{M::kAuto, "auto"}, EnumEntry{M::kGreedy, "greedy"},
                    EnumEntry{M::kExact, "exact"}};
}

struct TradeOptions {
  double budget_cost = 0.0;       ///< 0 = unlimited
  double budget_weight_kg = 0.0;  ///< 0 = unlimited
  double weight_detection = 1.0, weight_isolation = 1.0, weight_coverage = 1.0;
  /// w_fa: penalty per expected false alarm in the operating time, FA = sum of the effective
  /// tests' false-alarm probabilities (0 = the objective ignores false alarms).
  double weight_false_alarm = 0.0;
  TradeMethod method = TradeMethod::kAuto;
  int max_exact_candidates = 16;  ///< auto uses exact up to this many candidates (hard cap 24)
  double required_lead_time_h = 100.0;
  bool sensors_as_tests = true;
  bool lazy_greedy = true;  ///< CELF lazy evaluation of the greedy gains (false: plain greedy)
  static TradeOptions FromModel(const ModelSettings& s);
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct TradePoint {
  std::vector<int32_t> selected;  ///< candidate tests chosen (test indices), ascending
  double cost = 0, weight_kg = 0;
  double detection = 0, isolation = 0, coverage = 0;  ///< rate-weighted fractions
  double false_alarm = 0;  ///< sum of the effective tests' false-alarm probabilities
  double objective = 0;    ///< (wd D + wi I + wc C) / (wd + wi + wc) - w_fa FA
};

struct TradeResult {
  TradeMethod method = TradeMethod::kGreedy;
  std::vector<int32_t> candidates;  ///< non-baseline tests
  std::vector<int32_t> baseline;
  TradePoint none;                      ///< baseline only
  TradePoint best;                      ///< best set within budget
  TradePoint all;                       ///< every candidate fitted (ignores budget)
  std::vector<TradePoint> pareto;       ///< non-dominated (cost up, isolation up)
  std::vector<TradePoint> greedy_path;  ///< greedy only: the set after each addition
  int64_t evaluations = 0;
};

[[nodiscard]] TradeResult AnalyzeTrade(const CompiledModel& model, const TradeOptions& options);

/// Evaluates one fitted set (per test flags) - the objective of the trade study.
[[nodiscard]] TradePoint EvaluateFitted(const CompiledModel& model, const Signatures& sig,
                                        const std::vector<uint8_t>& fitted,
                                        const TradeOptions& options);

}  // namespace emaphm::design
