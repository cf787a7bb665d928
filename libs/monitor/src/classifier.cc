#include "emaphm/monitor/classifier.h"

#include <algorithm>
#include <map>

#include "emaphm/core/error.h"

namespace emaphm::monitor {

bool DirectionClassifierOptions::IsValid(std::string* error) const {
  if (!(shrinkage > 0.0 && shrinkage <= 1.0)) {
    if (error != nullptr) *error = "shrinkage must be in (0, 1]";
    return false;
  }
  return true;
}

Eigen::VectorXd DirectionClassifier::Direction(const Eigen::VectorXd& r) {
  const double n = r.norm();
  return n > 0.0 ? Eigen::VectorXd(r / n) : Eigen::VectorXd(r);
}

void DirectionClassifier::Fit(const Eigen::MatrixXd& r, const std::vector<int>& labels,
                              const DirectionClassifierOptions& options) {
  std::string why;
  EMAPHM_CHECK(options.IsValid(&why), why);
  EMAPHM_CHECK(std::size_t(r.rows()) == labels.size() && r.rows() > 0, "one label per row");
  const Eigen::Index d = r.cols();
  std::map<int, std::vector<Eigen::Index>> members;
  for (Eigen::Index i = 0; i < r.rows(); ++i) members[labels[std::size_t(i)]].push_back(i);
  classes_.clear();
  Eigen::MatrixXd means(d, Eigen::Index(members.size()));
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(d, d);
  Eigen::Index c = 0;
  for (const auto& [label, rows] : members) {
    classes_.push_back(label);
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(d);
    for (Eigen::Index i : rows) mu += Direction(r.row(i).transpose());
    mu /= double(rows.size());
    means.col(c++) = mu;
    for (Eigen::Index i : rows) {
      const Eigen::VectorXd u = Direction(r.row(i).transpose()) - mu;
      w += u * u.transpose();
    }
  }
  w /= double(std::max<Eigen::Index>(1, r.rows() - Eigen::Index(classes_.size())));
  double trace = w.trace() / double(d);
  if (!(trace > 0.0)) trace = 1.0 / double(d);
  const Eigen::MatrixXd s =
      (1.0 - options.shrinkage) * w + options.shrinkage * trace * Eigen::MatrixXd::Identity(d, d);
  const Eigen::LLT<Eigen::MatrixXd> llt(s);
  EMAPHM_CHECK(llt.info() == Eigen::Success, "classifier covariance not positive definite");
  weights_ = llt.solve(means);
  offsets_.resize(Eigen::Index(classes_.size()));
  for (Eigen::Index k = 0; k < offsets_.size(); ++k) {
    offsets_(k) = -0.5 * means.col(k).dot(weights_.col(k));
  }
}

int DirectionClassifier::Predict(const Eigen::VectorXd& r) const {
  EMAPHM_CHECK(fitted(), "classifier not fitted");
  const Eigen::VectorXd u = Direction(r);
  const Eigen::VectorXd score = weights_.transpose() * u + offsets_;
  Eigen::Index best = 0;
  score.maxCoeff(&best);
  return classes_[std::size_t(best)];
}

}  // namespace emaphm::monitor
