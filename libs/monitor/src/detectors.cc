#include "emaphm/monitor/detectors.h"

#include <algorithm>

#include "emaphm/core/error.h"

namespace emaphm::monitor {

Eigen::MatrixXd SelectColumns(const Eigen::MatrixXd& x, const std::vector<int>& columns) {
  Eigen::MatrixXd out(x.rows(), Eigen::Index(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) out.col(Eigen::Index(j)) = x.col(columns[j]);
  return out;
}

void PcaDetector::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) {
  Eigen::MatrixXd xs = SelectColumns(x, columns_);
  if (conditioned_) {
    conditioning_.Fit(xs, load);
    xs = conditioning_.Residuals(xs, load);
  }
  pca_ = PcaMonitor::Fit(xs, options_);
}

Eigen::MatrixXd PcaDetector::Evaluate(const Eigen::MatrixXd& x,
                                      const std::vector<double>& load) const {
  Eigen::MatrixXd xs = SelectColumns(x, columns_);
  if (conditioned_) xs = conditioning_.Residuals(xs, load);
  Eigen::MatrixXd out(x.rows(), 2);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const PcaMonitor::Statistics s = pca_.Evaluate(xs.row(i).transpose());
    out(i, 0) = s.t2;
    out(i, 1) = s.q;
  }
  return out;
}

Eigen::MatrixXd MahalanobisDetector::Select(const Eigen::MatrixXd& x) const {
  Eigen::MatrixXd xs = SelectColumns(x, columns_);
  EMAPHM_CHECK(references_.empty() || references_.size() == columns_.size(),
               "one reference column per column");
  for (std::size_t j = 0; j < references_.size(); ++j) {
    if (references_[j] >= 0) xs.col(Eigen::Index(j)) -= x.col(references_[j]);
  }
  return xs;
}

void MahalanobisDetector::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) {
  const Eigen::MatrixXd xs = Select(x);
  conditioning_.Fit(xs, load);
  const Eigen::MatrixXd r = conditioning_.Residuals(xs, load);
  const double dof = double(std::max<Eigen::Index>(1, r.rows() - conditioning_.basis_size()));
  Eigen::MatrixXd c = (r.transpose() * r) / dof;
  const Eigen::Index d = c.rows();
  c = (1.0 - shrinkage_) * c + shrinkage_ * Eigen::MatrixXd::Identity(d, d);
  llt_.compute(c);
  EMAPHM_CHECK(llt_.info() == Eigen::Success, "shrinkage covariance not positive definite");
}

Eigen::MatrixXd MahalanobisDetector::Evaluate(const Eigen::MatrixXd& x,
                                              const std::vector<double>& load) const {
  const Eigen::MatrixXd r = conditioning_.Residuals(Select(x), load);
  Eigen::MatrixXd out(x.rows(), 1);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXd v = r.row(i).transpose();
    out(i, 0) = v.dot(llt_.solve(v));
  }
  return out;
}

}  // namespace emaphm::monitor
