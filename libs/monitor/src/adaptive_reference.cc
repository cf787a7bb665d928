#include "emaphm/monitor/adaptive_reference.h"

#include "emaphm/core/error.h"

namespace emaphm::monitor {

bool AdaptiveReferenceOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(rate >= 0.0 && rate < 1.0)) return fail("adaptation rate must be in [0, 1)");
  if (!(margin > 0.0 && margin < 1.0)) return fail("adaptation margin must be in (0, 1)");
  if (!(max_offset > 0.0)) return fail("adaptation max_offset must be > 0");
  return true;
}

void AdaptiveReference::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load,
                            const AdaptiveReferenceOptions& options) {
  std::string why;
  EMAPHM_CHECK(options.IsValid(&why), why.c_str());
  options_ = options;
  levels_ = LoadConditioning(true);
  levels_.Fit(x, load);
  offsets_.clear();
  for (double f : load) {
    const int l = levels_.LevelOf(f);
    if (l >= 0 && std::size_t(l) >= offsets_.size()) {
      offsets_.resize(std::size_t(l) + 1, Eigen::RowVectorXd::Zero(x.cols()));
    }
  }
}

Eigen::RowVectorXd AdaptiveReference::Corrected(const Eigen::RowVectorXd& x, double load) const {
  const int l = levels_.LevelOf(load);
  if (l < 0 || std::size_t(l) >= offsets_.size()) return x;
  return x - offsets_[std::size_t(l)];
}

bool AdaptiveReference::Update(const Eigen::RowVectorXd& x, double load, double f) {
  const int l = levels_.LevelOf(load);
  if (l < 0 || std::size_t(l) >= offsets_.size() || !(f <= options_.margin) ||
      options_.rate == 0.0) {
    return false;
  }
  Eigen::RowVectorXd& b = offsets_[std::size_t(l)];
  const Eigen::RowVectorXd cap = options_.max_offset * levels_.LevelScale(l);
  b += options_.rate * (x - levels_.LevelMean(l) - b);
  b = b.cwiseMax(-cap).cwiseMin(cap);
  return true;
}

void AdaptiveReference::Reset() {
  for (Eigen::RowVectorXd& b : offsets_) b.setZero();
}

}  // namespace emaphm::monitor
