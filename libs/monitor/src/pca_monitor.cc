#include "emaphm/monitor/pca_monitor.h"

#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::monitor {

bool PcaOptions::IsValid(std::string* error) const {
  if (!(explained_variance > 0.0 && explained_variance <= 1.0)) {
    if (error != nullptr) *error = "explained_variance must be in (0, 1]";
    return false;
  }
  if (max_components < 0) {
    if (error != nullptr) *error = "max_components must be >= 0";
    return false;
  }
  return true;
}

PcaMonitor PcaMonitor::Fit(const Eigen::MatrixXd& x, const PcaOptions& options) {
  std::string why;
  EMAPHM_CHECK(options.IsValid(&why), why);
  EMAPHM_CHECK(x.rows() >= 2 && x.cols() >= 1, "PCA needs at least 2 samples");
  PcaMonitor m;
  const double n = double(x.rows());
  m.mean_ = x.colwise().mean().transpose();
  const Eigen::MatrixXd centred = x.rowwise() - m.mean_.transpose();
  m.scale_ = (centred.colwise().squaredNorm() / (n - 1.0)).cwiseSqrt().transpose();
  for (Eigen::Index j = 0; j < m.scale_.size(); ++j) {
    if (!(m.scale_(j) > 1e-300)) m.scale_(j) = 1.0;
  }
  const Eigen::MatrixXd z = centred * m.scale_.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd r = (z.transpose() * z) / (n - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(r);
  const Eigen::Index d = r.rows();
  m.eigenvalues_ = eig.eigenvalues().reverse().cwiseMax(0.0);
  const Eigen::MatrixXd vectors = eig.eigenvectors().rowwise().reverse();
  const double total = m.eigenvalues_.sum();
  Eigen::Index k = 0;
  double cum = 0.0;
  const Eigen::Index kmax =
      options.max_components > 0 ? std::min<Eigen::Index>(d, options.max_components) : d;
  while (k < kmax && m.eigenvalues_(k) > 1e-12 * total) {
    cum += m.eigenvalues_(k);
    ++k;
    if (cum >= options.explained_variance * total * (1.0 - 1e-12)) break;
  }
  if (k == 0) k = 1;
  m.loadings_ = vectors.leftCols(k);
  // Fix the sign of each eigenvector (largest-magnitude entry positive) for determinism.
  for (Eigen::Index i = 0; i < k; ++i) {
    Eigen::Index j = 0;
    m.loadings_.col(i).cwiseAbs().maxCoeff(&j);
    if (m.loadings_(j, i) < 0.0) m.loadings_.col(i) *= -1.0;
  }
  m.explained_ = total > 0.0 ? m.eigenvalues_.head(k).sum() / total : 1.0;
  return m;
}

Eigen::VectorXd PcaMonitor::Standardize(const Eigen::VectorXd& x) const {
  EMAPHM_CHECK(x.size() == mean_.size(), "feature count differs from the fitted PCA");
  return (x - mean_).cwiseQuotient(scale_);
}

PcaMonitor::Statistics PcaMonitor::Evaluate(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = Standardize(x);
  const Eigen::VectorXd t = loadings_.transpose() * z;
  Statistics s;
  const Eigen::Index k = loadings_.cols();
  for (Eigen::Index i = 0; i < k; ++i) s.t2 += t(i) * t(i) / eigenvalues_(i);
  s.q = (z - loadings_ * t).squaredNorm();
  return s;
}

Eigen::VectorXd PcaMonitor::T2Contributions(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = Standardize(x);
  const Eigen::VectorXd t = loadings_.transpose() * z;
  const Eigen::VectorXd w = t.cwiseQuotient(eigenvalues_.head(loadings_.cols()));
  return z.cwiseProduct(loadings_ * w);
}

Eigen::VectorXd PcaMonitor::QContributions(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = Standardize(x);
  const Eigen::VectorXd r = z - loadings_ * (loadings_.transpose() * z);
  return r.cwiseAbs2();
}

}  // namespace emaphm::monitor
