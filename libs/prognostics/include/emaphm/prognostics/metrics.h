#pragma once
// Offline prognostic metrics after Saxena, Celaya, Saha, Saxena and Goebel, "Metrics for offline
// evaluation of prognostic performance", IJPHM 1(1), 2010 — computed on the remaining useful
// life (RUL), as the paper defines them, not on the predicted time of the event.
//
// Notation: predictions i at times t_i with RUL distributions pi_i; true end of life t_EoL and
// true RUL r*(t) = t_EoL - t; t_P the first prediction, t_s the start of the unit's life;
// r_i the point prediction (the median of pi_i). Only predictions with t_P <= t_i < t_EoL count.
//
//  relative accuracy     RA_i = 1 - |r*(t_i) - r_i| / r*(t_i)            (can be negative)
//  alpha-lambda          t_lambda = t_P + lambda (t_EoL - t_P); the first prediction at or after
//                        t_lambda passes when pi_i[(1 - alpha) r*, (1 + alpha) r*] >= beta
//  prognostic horizon    PH = t_EoL - t_i for the first i with pi_i[r* - a, r* + a] >= beta,
//                        a = alpha_PH (t_EoL - t_s); 0 when never met
//  cumulative RA         CRA = sum_i w_i RA_i / sum_i w_i, uniform w_i = 1 or linear
//                        w_i = (t_i - t_P) / (t_EoL - t_P) (later predictions weigh more)
//  convergence           C = sqrt((x_c - t_P)^2 + y_c^2), the distance from (t_P, 0) to the
//                        centroid of the area under M_i = |r*(t_i) - r_i| between t_P and the
//                        last prediction:
//                          x_c = sum (t_{i+1}^2 - t_i^2) M_i / (2 sum (t_{i+1} - t_i) M_i),
//                          y_c = sum (t_{i+1} - t_i) M_i^2 / (2 sum (t_{i+1} - t_i) M_i);
//                        reported in s and normalised by t_EoL - t_P (0 = perfect)
//  interval coverage     share of predictions whose central c interval of pi_i holds r*(t_i)

#include <array>
#include <span>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"

namespace emaphm::prognostics {

/// Number of stored quantiles of a RUL distribution: q = 0, 0.01, ..., 1.
inline constexpr int kQuantileCount = 101;

/// One prediction: its time and its RUL distribution as quantiles (+inf where the samples did
/// not reach the threshold within the prediction horizon).
struct RulPrediction {
  double time = 0.0;                               ///< [s] t_i
  std::array<double, kQuantileCount> quantiles{};  ///< [s] RUL quantile k / 100

  /// Quantile q in [0, 1], linear between the stored ones.
  [[nodiscard]] double Quantile(double q) const;
  [[nodiscard]] double Median() const { return quantiles[50]; }
  /// Probability that the RUL lies in [lo, hi], from the piecewise-linear CDF through the
  /// stored quantiles.
  [[nodiscard]] double ProbabilityWithin(double lo, double hi) const;
};

/// Quantiles of a sorted sample set into `out` (linear interpolation between order statistics,
/// position q (n - 1)); the samples must be sorted ascending.
void QuantilesOfSorted(std::span<const double> sorted, std::array<double, kQuantileCount>* out);

enum class CraWeighting { kUniform, kLinear };
constexpr auto EnumNames(CraWeighting) {
  return std::array{EnumEntry{CraWeighting::kUniform, "uniform"},
                    EnumEntry{CraWeighting::kLinear, "linear"}};
}

struct MetricOptions {
  double alpha = 0.2;          ///< [1] alpha-lambda cone: +-alpha r*
  double beta = 0.5;           ///< [1] probability mass required within the bounds
  double horizon_alpha = 0.1;  ///< [1] PH bounds: +-horizon_alpha (t_EoL - t_s)
  double life_start = 0.0;     ///< [s] t_s
  /// lambda values of the alpha-lambda sweep (in [0, 1]; RA is reported at the same values).
  std::vector<double> lambdas = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  CraWeighting cra_weighting = CraWeighting::kLinear;
  /// Central interval probabilities whose coverage is reported.
  std::vector<double> coverage_levels = {0.5, 0.9};

  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// RA = 1 - |r* - r| / r*.
[[nodiscard]] double RelativeAccuracy(double true_rul, double predicted_rul);

/// The convergence C [s] of a metric series M_i at times t_i (header formula); 0 if every M_i
/// is 0, NaN with fewer than two points.
[[nodiscard]] double Convergence(std::span<const double> times, std::span<const double> metric,
                                 double first_prediction_time);

/// Spearman's rank correlation (ties get their average rank); NaN if either variable is
/// constant or there are fewer than two points.
[[nodiscard]] double SpearmanRho(std::span<const double> x, std::span<const double> y);

struct AlphaLambdaPoint {
  double lambda = 0.0;
  double time = 0.0;             ///< [s] t_lambda
  bool evaluated = false;        ///< a prediction existed in [t_lambda, t_EoL)
  double prediction_time = 0.0;  ///< [s] t_i of the prediction used
  double probability = 0.0;      ///< pi_i within (1 +- alpha) r*
  bool pass = false;
  double relative_accuracy = 0.0;  ///< RA of that prediction (NaN if not evaluated)
};

struct TrajectoryMetrics {
  double end_of_life = 0.0;                    ///< [s] t_EoL
  double first_prediction = 0.0;               ///< [s] t_P
  int predictions = 0;                         ///< predictions in [t_P, t_EoL)
  double prognostic_horizon = 0.0;             ///< [s]
  double prognostic_horizon_fraction = 0.0;    ///< PH / (t_EoL - t_s)
  std::vector<AlphaLambdaPoint> alpha_lambda;  ///< one per MetricOptions::lambdas
  double cumulative_relative_accuracy = 0.0;
  double convergence = 0.0;      ///< C / (t_EoL - t_P)
  double convergence_s = 0.0;    ///< [s] C
  std::vector<double> coverage;  ///< per MetricOptions::coverage_levels, over the predictions
};

/// All metrics of one trajectory's predictions (sorted by time) against its true end of life.
/// Throws InputError when no prediction lies before t_EoL.
[[nodiscard]] TrajectoryMetrics EvaluateTrajectory(std::span<const RulPrediction> predictions,
                                                   double end_of_life,
                                                   const MetricOptions& options);

/// Warning lead time [s] for a required lead L: t_EoL - t_w, t_w the time of the first
/// prediction before t_EoL whose RUL quantile `quantile` (the lower bound of the reported
/// interval) is <= L; 0 when no prediction before t_EoL gives that warning. The warning is
/// timely when the lead is >= L.
[[nodiscard]] double WarningLeadTime(std::span<const RulPrediction> predictions,
                                     double end_of_life, double required_lead, double quantile);

}  // namespace emaphm::prognostics
