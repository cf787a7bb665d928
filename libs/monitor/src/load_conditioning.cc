#include "emaphm/monitor/load_conditioning.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "emaphm/core/error.h"

namespace emaphm::monitor {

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
  basis_size_ = !conditioned_                                      ? 1
                : distinct.size() >= 3 && distinct_abs.size() >= 2 ? 3
                                                                   : (distinct.size() >= 2 ? 2 : 1);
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
  // Discrete load levels.
  levels_.clear();
  if (!conditioned_) return;
  std::vector<double> levels;
  std::vector<int> member(load.size(), -1);
  for (std::size_t i = 0; i < load.size(); ++i) {
    for (std::size_t l = 0; l < levels.size(); ++l) {
      if (std::abs(load[i] - levels[l]) <= 0.005 * std::max(1.0, std::abs(levels[l]))) {
        member[i] = int(l);
        break;
      }
    }
    if (member[i] < 0) {
      member[i] = int(levels.size());
      levels.push_back(load[i]);
    }
  }
  if (levels.size() > 10) return;
  std::vector<int> count(levels.size(), 0);
  for (int m : member) ++count[std::size_t(m)];
  for (int c : count) {
    if (c < kMinLevelCycles) return;
  }
  const auto nl = Eigen::Index(levels.size());
  level_mean_ = Eigen::MatrixXd::Zero(nl, x.cols());
  level_scale_ = Eigen::MatrixXd::Zero(nl, x.cols());
  for (Eigen::Index i = 0; i < n; ++i) level_mean_.row(member[std::size_t(i)]) += x.row(i);
  for (Eigen::Index l = 0; l < nl; ++l) level_mean_.row(l) /= double(count[std::size_t(l)]);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int l = member[std::size_t(i)];
    level_scale_.row(l) += (x.row(i) - level_mean_.row(l)).cwiseAbs2();
  }
  for (Eigen::Index l = 0; l < nl; ++l) {
    level_scale_.row(l) = (level_scale_.row(l) / double(count[std::size_t(l)] - 1)).cwiseSqrt();
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      if (!(level_scale_(l, j) > 1e-300)) level_scale_(l, j) = 1.0;
    }
  }
  levels_ = levels;
}

int LoadConditioning::LevelOf(double load) const {
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    if (std::abs(load - levels_[l]) <= 0.005 * std::max(1.0, std::abs(levels_[l]))) return int(l);
  }
  return -1;
}

Eigen::MatrixXd LoadConditioning::Residuals(const Eigen::MatrixXd& x,
                                            const std::vector<double>& load) const {
  Eigen::MatrixXd r(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const int l = LevelOf(load[std::size_t(i)]);
    if (l >= 0) {
      r.row(i) = (x.row(i) - level_mean_.row(l)).cwiseQuotient(level_scale_.row(l));
    } else {
      r.row(i) = (x.row(i) - Basis(load[std::size_t(i)]) * beta_).cwiseQuotient(scale_.transpose());
    }
  }
  return r;
}

}  // namespace emaphm::monitor
