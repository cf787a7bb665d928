#pragma once
// Knowledge-level fusion: isolation as a posterior over failure modes.
//
// Hypotheses: failure modes m = 0..M-1 (one is known to be present). Prior P(m) = r_m / sum r
// with r_m the FMECA's mode rate (per 10^6 h; a Weibull mode its equivalent rate). Evidence:
// the diagnosis output y in 0..K-1 (an isolated class, or "none" for no detection), with the
// likelihood measured as a confusion matrix n_my (campaign runs or held-out rig cycles of mode m
// that gave output y), smoothed additively by a:
//   L(y | m) = (n_my + a) / (n_m + K a),            n_m = sum_y n_my
// Bayes' rule:
//   P(m | y) = P(m) L(y | m) / sum_k P(k) L(y | k).
// A decision rule d maps each output to a mode (or -1: no decision). Its prior-weighted
// accuracy on a confusion matrix c_my (the field mix of modes, not the test's own mix):
//   A(d) = sum_m P(m) sum_{y : d(y) = m} c_my / c_m
// (modes without cycles in c are skipped and the prior renormalised over the others). The MAP
// rule d(y) = argmax_m P(m | y) maximises A on the matrix the likelihood was measured on.

#include <string>
#include <vector>

namespace emaphm::fusion {

/// Counts of outputs (columns) per true failure mode (rows).
struct ConfusionTable {
  std::vector<std::string> modes;    ///< row labels
  std::vector<std::string> outputs;  ///< column labels
  std::vector<std::vector<double>> counts;  ///< modes x outputs, >= 0
};

struct PosteriorOptions {
  double smoothing = 0.5;  ///< a > 0 (0.5: Jeffreys)
  [[nodiscard]] bool IsValid(std::string* error) const;
};

class ModePosterior {
 public:
  /// `rates`: one prior rate >= 0 per row of `likelihood`, not all zero. Throws InputError for
  /// mismatched sizes, negative counts or rates, or a zero total rate.
  ModePosterior(const ConfusionTable& likelihood, std::vector<double> rates,
                const PosteriorOptions& options = {});

  [[nodiscard]] int modes() const { return int(prior_.size()); }
  [[nodiscard]] int outputs() const { return outputs_; }
  /// P(m), normalised.
  [[nodiscard]] const std::vector<double>& prior() const { return prior_; }
  /// L(y | m).
  [[nodiscard]] double Likelihood(int mode, int output) const;
  /// P(m | y) for every mode.
  [[nodiscard]] std::vector<double> Posterior(int output) const;
  /// argmax_m P(m | y) (lowest index on ties).
  [[nodiscard]] int MapMode(int output) const;
  /// The MAP rule for every output.
  [[nodiscard]] std::vector<int> MapRule() const;

 private:
  std::vector<double> prior_;
  std::vector<std::vector<double>> likelihood_;
  int outputs_ = 0;
};

/// A(d) of `rule` (one mode index or -1 per output) on `table`, weighted by `prior` (one per
/// row; renormalised over rows with counts). NaN when no row has counts.
[[nodiscard]] double PriorWeightedAccuracy(const ConfusionTable& table,
                                           const std::vector<double>& prior,
                                           const std::vector<int>& rule);

}  // namespace emaphm::fusion
