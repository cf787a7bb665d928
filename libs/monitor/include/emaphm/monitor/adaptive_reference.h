#pragma once
// A healthy reference that follows slow healthy drift without learning a fault.
//
// Per discrete load level l (load_conditioning.h) the reference keeps an offset b_l of the raw
// features from the training mean m_l; detectors see the drift-corrected row x' = x - b_l. After
// each observation with monitor value f (alarm at f > 1), the offset moves towards the
// observation only when that observation is judged healthy with a margin:
//   b_l <- clamp(b_l + lambda (x - m_l - b_l), -c s_l, +c s_l)   if f <= margin,
// unchanged otherwise (s_l = healthy standard deviation at the level, c = max_offset). A fault
// that alarms (f > 1 > margin) is never learned; a slow healthy drift of rate << lambda s per
// observation is followed; the clamp bounds what a slowly growing fault below the margin can
// ever hide to c standard deviations. Loads that match no level are not adapted.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "emaphm/monitor/load_conditioning.h"

namespace emaphm::monitor {

struct AdaptiveReferenceOptions {
  double rate = 0.1;        ///< lambda in [0, 1): weight of one healthy observation (0 = fixed)
  double margin = 0.5;      ///< update only when f <= margin, in (0, 1)
  double max_offset = 3.0;  ///< c > 0: |b_lj| <= c s_lj
  [[nodiscard]] bool IsValid(std::string* error) const;
};

class AdaptiveReference {
 public:
  /// Fits the level means and scales on healthy rows; all offsets start at zero.
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load,
           const AdaptiveReferenceOptions& options = {});
  /// x - b_l for the level of `load` (x itself when the load matches no level).
  [[nodiscard]] Eigen::RowVectorXd Corrected(const Eigen::RowVectorXd& x, double load) const;
  /// Updates the offset of the level of `load` with observation `x` and its monitor value `f`
  /// (computed on Corrected(x, load)); returns whether the reference moved.
  bool Update(const Eigen::RowVectorXd& x, double load, double f);
  /// Sets every offset back to zero (a new stream).
  void Reset();
  /// Offset b_l of level `level`.
  [[nodiscard]] const Eigen::RowVectorXd& offset(int level) const {
    return offsets_[std::size_t(level)];
  }

 private:
  AdaptiveReferenceOptions options_;
  LoadConditioning levels_;
  std::vector<Eigen::RowVectorXd> offsets_;
};

}  // namespace emaphm::monitor
