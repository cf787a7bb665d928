#include "emaphm/diagnosis/rig_detectors.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "emaphm/core/error.h"

namespace emaphm::diagnosis {

Eigen::MatrixXd SelectColumns(const Eigen::MatrixXd& x, const std::vector<int>& columns) {
  Eigen::MatrixXd out(x.rows(), Eigen::Index(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) out.col(Eigen::Index(j)) = x.col(columns[j]);
  return out;
}

Eigen::RowVectorXd LoadConditioning::Basis(double load) const {
  Eigen::RowVectorXd b(basis_size_);
  b(0) = 1.0;
  if (basis_size_ > 1) b(1) = load;
  if (basis_size_ > 2) b(2) = std::abs(load);
  return b;
}

void LoadConditioning::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) {
  EMAPHM_CHECK(std::size_t(x.rows()) == load.size(), "one load per row");
  std::set<double> distinct(load.begin(), load.end());
  std::set<double> distinct_abs;
  for (double f : load) distinct_abs.insert(std::abs(f));
  basis_size_ = !conditioned_ ? 1 : distinct.size() >= 3 && distinct_abs.size() >= 2 ? 3 : (distinct.size() >= 2 ? 2 : 1);
  const Eigen::Index n = x.rows();
  EMAPHM_CHECK(n > basis_size_, "too few healthy cycles for load conditioning");
  Eigen::MatrixXd a(n, basis_size_);
  for (Eigen::Index i = 0; i < n; ++i) a.row(i) = Basis(load[std::size_t(i)]);
  beta_ = a.colPivHouseholderQr().solve(x);
  const Eigen::MatrixXd res = x - a * beta_;
  scale_ = (res.colwise().squaredNorm() / double(n - basis_size_)).cwiseSqrt().transpose();
  for (Eigen::Index j = 0; j < scale_.size(); ++j) {
    if (!(scale_(j) > 1e-300)) scale_(j) = 1.0;
  }
}

Eigen::MatrixXd LoadConditioning::Residuals(const Eigen::MatrixXd& x,
                                            const std::vector<double>& load) const {
  Eigen::MatrixXd r(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    r.row(i) = (x.row(i) - Basis(load[std::size_t(i)]) * beta_).cwiseQuotient(scale_.transpose());
  }
  return r;
}

void PcaRigDetector::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) {
  Eigen::MatrixXd xs = SelectColumns(x, columns_);
  if (conditioned_) {
    conditioning_.Fit(xs, load);
    xs = conditioning_.Residuals(xs, load);
  }
  pca_ = PcaMonitor::Fit(xs, options_);
}

Eigen::MatrixXd PcaRigDetector::Evaluate(const Eigen::MatrixXd& x,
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

void MahalanobisRigDetector::Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) {
  const Eigen::MatrixXd xs = SelectColumns(x, columns_);
  conditioning_.Fit(xs, load);
  const Eigen::MatrixXd r = conditioning_.Residuals(xs, load);
  const double dof = double(std::max<Eigen::Index>(1, r.rows() - conditioning_.basis_size()));
  Eigen::MatrixXd c = (r.transpose() * r) / dof;
  const Eigen::Index d = c.rows();
  c = (1.0 - shrinkage_) * c + shrinkage_ * Eigen::MatrixXd::Identity(d, d);
  llt_.compute(c);
  EMAPHM_CHECK(llt_.info() == Eigen::Success, "shrinkage covariance not positive definite");
}

Eigen::MatrixXd MahalanobisRigDetector::Evaluate(const Eigen::MatrixXd& x,
                                                 const std::vector<double>& load) const {
  const Eigen::MatrixXd r = conditioning_.Residuals(SelectColumns(x, columns_), load);
  Eigen::MatrixXd out(x.rows(), 1);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXd v = r.row(i).transpose();
    out(i, 0) = v.dot(llt_.solve(v));
  }
  return out;
}

}  // namespace emaphm::diagnosis
