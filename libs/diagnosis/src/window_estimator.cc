#include "emaphm/diagnosis/window_estimator.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>

#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

namespace {

// The unknowns in the diagnosis's own namespace "diag.estimate." (estimated, lumped quantities
// of the reduced model, not simulator parameters), with units and meaning.
struct ParamInfo {
  const char* name;
  const char* unit;
  const char* description;
};
constexpr std::array<ParamInfo, kNumParams> kParams = {{
    {"diag.estimate.kappa", "1", "torque-constant ratio kappa = k_t,eff / k_t"},
    {"diag.estimate.coulomb", "N*m", "Coulomb friction torque tau_c at the motor shaft"},
    {"diag.estimate.viscous", "N*m*s/rad", "viscous friction coefficient b at the motor shaft"},
    {"diag.estimate.resistance_ref", "ohm", "phase resistance R_ref at the reference temperature"},
    {"diag.estimate.sensor_gain", "1", "position-sensor gain g"},
    {"diag.estimate.sensor_bias", "m", "position-sensor bias"},
    {"diag.estimate.inertia", "kg*m^2", "inertia J at the motor shaft (rotor and drivetrain)"},
    {"diag.estimate.efficiency_drive", "1", "driving-quadrant transmission efficiency eta_d"},
}};

enum class Equation { kTorque, kPower, kPosition };

// Leverage cap of the HC3 floor: a residual that alone determines a parameter (h -> 1) raises
// its sigma a hundredfold, which the max_kappa_sigma rule then reports as not identifiable.
constexpr double kMaxLeverage = 0.99;

// The unknowns p (ParamIndex order) as a model state.
ModelState ToState(const double* p) {
  ModelState s;
  s.kappa = p[kKappa];
  s.coulomb = p[kCoulomb];
  s.viscous = p[kViscous];
  s.resistance_ref = p[kResistance];
  s.gain = p[kGain];
  s.bias = p[kBias];
  s.inertia = p[kInertia];
  s.efficiency_drive = p[kEfficiencyDrive];
  return s;
}

// Normalised residual of one equation for one bin and its gradient with respect to the
// unknowns (analytic; used by the Ceres cost functions and by the covariance).
double Residual(Equation eq, const ReducedModelParams& m, const ResidualScales& sc, const Bin& b,
                const double* p, double* grad) {
  const ModelState s = ToState(p);
  if (grad != nullptr) std::fill(grad, grad + kNumParams, 0.0);
  switch (eq) {
    case Equation::kTorque: {
      // In measured-current units, r_tau / kappa (header).
      const double inv = 1.0 / (sc.torque * s.kappa);
      const double r = TorqueResidual(m, s, b);
      if (grad != nullptr) {
        grad[kKappa] = (s.kappa * m.torque_constant * b.i_eq - r) * inv / s.kappa;
        grad[kCoulomb] = -SmoothSign(b.w / m.friction_smoothing_speed) * inv;
        grad[kViscous] = -b.w * inv;
        grad[kInertia] = -b.dw * inv;
        if (DrivingQuadrant(m, b.force, b.w)) {
          grad[kEfficiencyDrive] =
              m.Scale() * b.force / (s.efficiency_drive * s.efficiency_drive) * inv;
        }
      }
      return r * inv;
    }
    case Equation::kPower: {
      const double inv = 1.0 / sc.power;
      if (grad != nullptr) {
        const double factor = 1.0 + m.temp_coefficient * (b.temperature - m.temp_ref);
        grad[kKappa] =
            -(s.resistance_ref * factor * b.sum_i2 + m.torque_constant * b.i_eq * b.w) * inv;
        grad[kResistance] = -s.kappa * factor * b.sum_i2 * inv;
      }
      return PowerResidual(m, s, b) * inv;
    }
    case Equation::kPosition: {
      const double inv = 1.0 / sc.position;
      if (grad != nullptr) {
        grad[kGain] = -m.EncoderPosition(b.theta, b.force) * inv;
        grad[kBias] = -inv;
      }
      return PositionResidual(m, s, b) * inv;
    }
  }
  return 0.0;
}

// Prior residual (p[index] - mean) / sigma.
class PriorCost final : public ceres::SizedCostFunction<1, kNumParams> {
 public:
  PriorCost(int index, double mean, double sigma) : index_(index), mean_(mean), sigma_(sigma) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = (parameters[0][index_] - mean_) / sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::fill(jacobians[0], jacobians[0] + kNumParams, 0.0);
      jacobians[0][index_] = 1.0 / sigma_;
    }
    return true;
  }

 private:
  int index_;
  double mean_, sigma_;
};

class BinCost final : public ceres::SizedCostFunction<1, kNumParams> {
 public:
  BinCost(Equation eq, const ReducedModelParams* m, const ResidualScales* sc, const Bin* b)
      : eq_(eq), m_(m), sc_(sc), b_(b) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    double* g = (jacobians != nullptr && jacobians[0] != nullptr) ? jacobians[0] : nullptr;
    residuals[0] = Residual(eq_, *m_, *sc_, *b_, parameters[0], g);
    return std::isfinite(residuals[0]);
  }

 private:
  Equation eq_;
  const ReducedModelParams* m_;
  const ResidualScales* sc_;
  const Bin* b_;
};

// psi'(r) = d(rho'(r^2) r)/dr of the loss, as a function of s = r^2.
double LossCurvature(const WindowEstimatorOptions& o, double s) {
  const double a2 = o.loss_scale * o.loss_scale;
  switch (o.loss) {
    case LossKind::kNone:
      return 1.0;
    case LossKind::kHuber:
      return s <= a2 ? 1.0 : 0.0;
    case LossKind::kCauchy: {
      const double q = 1.0 + s / a2;
      return (1.0 - s / a2) / (q * q);
    }
  }
  return 1.0;
}

// rho'(s) of the loss, s = r^2 (IRLS weight of a residual).
double LossWeight(const WindowEstimatorOptions& o, double s) {
  const double a2 = o.loss_scale * o.loss_scale;
  switch (o.loss) {
    case LossKind::kNone:
      return 1.0;
    case LossKind::kHuber:
      return s <= a2 ? 1.0 : o.loss_scale / std::sqrt(s);
    case LossKind::kCauchy:
      return 1.0 / (1.0 + s / a2);
  }
  return 1.0;
}

// Which parameter groups the window can identify (header of window_estimator.h).
struct Excitation {
  bool electrical = true;
  bool position = true;
  int valid_bins = 0;
  uint32_t flags = 0;
};

Excitation CheckExcitation(const ReducedModelParams& model, const WindowEstimatorOptions& options,
                           const std::vector<Bin>& bins) {
  Excitation x;
  int valid = 0, moving = 0, forward = 0;
  double th_min = bins.front().theta, th_max = th_min;
  for (const Bin& b : bins) {
    th_min = std::min(th_min, b.theta);
    th_max = std::max(th_max, b.theta);
    if (!b.electrical_valid) continue;
    ++valid;
    if (std::abs(b.w) > options.min_speed) {
      ++moving;
      if (b.w > 0.0) ++forward;
    }
  }
  x.valid_bins = valid;
  const double n_bins = static_cast<double>(bins.size());
  if (valid < 2 * kNumParams || valid < options.min_valid_fraction * n_bins) {
    x.electrical = false;
    x.flags |= kFlagInsufficientData;
  } else if (moving < options.min_moving_fraction * valid ||
             std::min(forward, moving - forward) < options.min_direction_fraction * moving) {
    x.electrical = false;
    x.flags |= kFlagLowExcitation;
  }
  x.position =
      std::abs(model.Scale()) * (th_max - th_min) >= options.min_position_range && bins.size() >= 4;
  if (!x.position) x.flags |= kFlagPositionLowExcitation;
  return x;
}

// Prior of eta_d: the tracked value where the tracker has identified it, else the calibrated
// value with the configured relative sigma (0: held fixed at the calibrated value). A tracked
// value is held fixed in the window (the window cannot identify eta_d at constant load); its
// uncertainty `held_sigma` is propagated into the covariance.
struct EfficiencyPrior {
  double mean = 0.0, sigma = 0.0, held_sigma = 0.0;
};

EfficiencyPrior MakeEfficiencyPrior(const ReducedModelParams& model,
                                    const WindowEstimatorOptions& options,
                                    const EfficiencyEstimate* efficiency) {
  EfficiencyPrior e;
  e.mean = model.efficiency_drive;
  e.sigma = options.prior_efficiency_drive * model.efficiency_drive;
  if (efficiency != nullptr && efficiency->identified) {
    const double to_model = model.efficiency_drive_tracked_ref > 0.0
                                ? model.efficiency_drive / model.efficiency_drive_tracked_ref
                                : 1.0;
    e.mean = std::min(efficiency->value * to_model, 1.0);
    e.sigma = 0.0;
    e.held_sigma =
        std::max(efficiency->sigma * to_model, options.min_sigma_efficiency_drive * e.mean);
  }
  return e;
}

// The window's least-squares problem: start values (solved in place), held parameters and the
// residual list (equation, bin).
struct WindowProblem {
  double p[kNumParams] = {};
  std::vector<int> constant;  // sorted
  std::vector<Equation> eqs;
  std::vector<const Bin*> eq_bins;
  [[nodiscard]] bool IsConstant(int k) const {
    return std::binary_search(constant.begin(), constant.end(), k);
  }
};

WindowProblem SetUpProblem(const ReducedModelParams& model, const WindowEstimatorOptions& options,
                           const std::vector<Bin>& bins, const Excitation& x,
                           const EfficiencyPrior& eta) {
  WindowProblem w;
  const ModelState nominal = NominalState(model);
  const double start[kNumParams] = {nominal.kappa,          nominal.coulomb, nominal.viscous,
                                    nominal.resistance_ref, nominal.gain,    nominal.bias,
                                    nominal.inertia,        eta.mean};
  std::copy(start, start + kNumParams, w.p);
  std::vector<int>& constant = w.constant;
  if (!x.electrical || !options.estimate_viscous) constant.push_back(kViscous);
  if (!x.electrical) {
    constant.push_back(kKappa);
    constant.push_back(kCoulomb);
  }
  if (!x.electrical || !(options.prior_inertia > 0.0)) constant.push_back(kInertia);
  if (!x.electrical || !(eta.sigma > 0.0)) constant.push_back(kEfficiencyDrive);
  if (!x.electrical || !options.estimate_resistance) constant.push_back(kResistance);
  if (!x.position) {
    constant.push_back(kGain);
    constant.push_back(kBias);
  }
  std::sort(constant.begin(), constant.end());
  w.eqs.reserve(3 * bins.size());
  w.eq_bins.reserve(3 * bins.size());
  for (const Bin& b : bins) {
    if (x.electrical && b.electrical_valid && std::abs(b.w) > options.min_speed) {
      w.eqs.push_back(Equation::kTorque);
      w.eq_bins.push_back(&b);
      w.eqs.push_back(Equation::kPower);
      w.eq_bins.push_back(&b);
    }
    if (x.position) {
      w.eqs.push_back(Equation::kPosition);
      w.eq_bins.push_back(&b);
    }
  }
  return w;
}

void SetBounds(const ReducedModelParams& model, double* p, ceres::Problem* problem) {
  problem->SetParameterLowerBound(p, kKappa, 0.2);
  problem->SetParameterUpperBound(p, kKappa, 1.5);
  problem->SetParameterLowerBound(p, kCoulomb, 0.0);
  problem->SetParameterUpperBound(p, kCoulomb, 2.0 * model.TorqueCapacity() + model.coulomb);
  problem->SetParameterLowerBound(p, kViscous, 0.0);
  problem->SetParameterLowerBound(p, kResistance, 0.2 * model.resistance_ref);
  problem->SetParameterUpperBound(p, kResistance, 5.0 * model.resistance_ref);
  problem->SetParameterLowerBound(p, kGain, 0.5);
  problem->SetParameterUpperBound(p, kGain, 1.5);
  problem->SetParameterLowerBound(p, kInertia, 0.0);
  problem->SetParameterLowerBound(p, kEfficiencyDrive, 0.3);
  problem->SetParameterUpperBound(p, kEfficiencyDrive, 1.0);
  problem->SetParameterLowerBound(p, kBias, -0.5);
  problem->SetParameterUpperBound(p, kBias, 0.5);
}

// Robust bounded MAP fit (Ceres) of the free parameters; w->p holds the solution.
void Solve(const ReducedModelParams& model, const ResidualScales& scales,
           const WindowEstimatorOptions& options, const EfficiencyPrior& eta, WindowProblem* w,
           WindowEstimate* est) {
  double* p = w->p;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = false;
  ceres::Problem problem(po);
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == LossKind::kHuber)
    loss = std::make_unique<ceres::HuberLoss>(options.loss_scale);
  if (options.loss == LossKind::kCauchy)
    loss = std::make_unique<ceres::CauchyLoss>(options.loss_scale);
  std::deque<BinCost> costs;
  for (std::size_t k = 0; k < w->eqs.size(); ++k) {
    costs.emplace_back(w->eqs[k], &model, &scales, w->eq_bins[k]);
    problem.AddResidualBlock(&costs.back(), loss.get(), p);
  }
  PriorCost prior_r(kResistance, model.resistance_ref,
                    options.prior_resistance * model.resistance_ref);
  PriorCost prior_b(kViscous, model.viscous, options.prior_viscous);
  PriorCost prior_j(kInertia, model.inertia,
                    std::max(options.prior_inertia * model.inertia, 1e-12));
  if (!w->IsConstant(kInertia)) problem.AddResidualBlock(&prior_j, nullptr, p);
  PriorCost prior_eta(kEfficiencyDrive, eta.mean, std::max(eta.sigma, 1e-12));
  if (!w->IsConstant(kEfficiencyDrive)) problem.AddResidualBlock(&prior_eta, nullptr, p);
  if (!w->IsConstant(kResistance) && options.prior_resistance > 0.0) {
    problem.AddResidualBlock(&prior_r, nullptr, p);
  }
  if (!w->IsConstant(kViscous) && options.prior_viscous > 0.0) {
    problem.AddResidualBlock(&prior_b, nullptr, p);
  }
  std::unique_ptr<ceres::SubsetManifold> manifold;
  if (!w->constant.empty()) {
    manifold = std::make_unique<ceres::SubsetManifold>(kNumParams, w->constant);
    problem.SetManifold(p, manifold.get());
  }
  SetBounds(model, p, &problem);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  est->iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable() || summary.termination_type == ceres::NO_CONVERGENCE) {
    est->flags |= kFlagNotConverged;
  }
}

// Sigma of the Gaussian prior on parameter k (0 = none).
double PriorSigma(const ReducedModelParams& model, const WindowEstimatorOptions& options,
                  const EfficiencyPrior& eta, int k) {
  double sig = 0.0;
  if (k == kResistance && options.prior_resistance > 0.0) {
    sig = options.prior_resistance * model.resistance_ref;
  }
  if (k == kViscous && options.prior_viscous > 0.0) sig = options.prior_viscous;
  if (k == kInertia) sig = std::max(options.prior_inertia * model.inertia, 1e-12);
  if (k == kEfficiencyDrive) sig = std::max(eta.sigma, 1e-12);
  return sig;
}

// Curvature of each equation: the mean of psi'(r) over its residuals (Huber's asymptotic
// covariance of an M-estimator; the IRLS weight rho' would overstate the curvature of the
// residuals in the loss's linear zone), floored so that a window of outliers stays finite.
std::array<double, 3> EquationCurvature(const ReducedModelParams& model,
                                        const ResidualScales& scales,
                                        const WindowEstimatorOptions& options,
                                        const WindowProblem& w) {
  double curv_sum[3] = {0.0, 0.0, 0.0};
  int curv_n[3] = {0, 0, 0};
  for (std::size_t k = 0; k < w.eqs.size(); ++k) {
    const double r = Residual(w.eqs[k], model, scales, *w.eq_bins[k], w.p, nullptr);
    const int e = static_cast<int>(w.eqs[k]);
    curv_sum[e] += LossCurvature(options, r * r);
    ++curv_n[e];
  }
  std::array<double, 3> curv{};
  for (int e = 0; e < 3; ++e) {
    curv[e] = curv_n[e] > 0 ? std::max(curv_sum[e] / curv_n[e], 0.1) : 1.0;
  }
  return curv;
}

// Covariance of the free parameters: autocorrelation-consistent sandwich (header comment), and
// the normalised residual RMS of each equation.
void Covariance(const ReducedModelParams& model, const ResidualScales& scales,
                const WindowEstimatorOptions& options, const std::vector<Bin>& bins,
                const EfficiencyPrior& eta, const WindowProblem& w, WindowEstimate* est) {
  std::vector<int> free_idx;
  for (int k = 0; k < kNumParams; ++k) {
    if (!w.IsConstant(k)) free_idx.push_back(k);
  }
  const int nf = static_cast<int>(free_idx.size());
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(nf, nf);
  // Score of each bin (in window order; bins without residuals keep a zero score).
  Eigen::MatrixXd score = Eigen::MatrixXd::Zero(nf, static_cast<Eigen::Index>(bins.size()));
  double ss[3] = {0.0, 0.0, 0.0};
  int cnt[3] = {0, 0, 0};
  double g[kNumParams];
  const std::array<double, 3> curv = EquationCurvature(model, scales, options, w);
  // Cross-curvature with a held eta_d: the estimate moves by -H^-1 c per unit of eta_d.
  Eigen::VectorXd cross_eta = Eigen::VectorXd::Zero(nf);
  // Per residual: gradient (free parameters), psi and curvature, for the leverage correction.
  const bool leverage = options.leverage_correction;
  const auto n_res = static_cast<Eigen::Index>(w.eqs.size());
  Eigen::MatrixXd grads(leverage ? nf : 0, leverage ? n_res : 0);
  Eigen::VectorXd psis(leverage ? n_res : 0), curvs(leverage ? n_res : 0);
  for (std::size_t k = 0; k < w.eqs.size(); ++k) {
    const double r = Residual(w.eqs[k], model, scales, *w.eq_bins[k], w.p, g);
    const double s = r * r;
    const int e = static_cast<int>(w.eqs[k]);
    if (e == static_cast<int>(Equation::kPosition) ||
        !(w.eq_bins[k]->ripple_passband || w.eq_bins[k]->near_limit)) {
      // the residual RMS leaves out the bins that pass the aliased ripple or still carry the
      // drive's recovery from the current limit
      ss[e] += s;
      ++cnt[e];
    }
    const double psi = LossWeight(options, s) * r;  // psi(r) = rho'(r^2) r
    const double c_e = curv[e];
    const auto j = static_cast<Eigen::Index>(w.eq_bins[k] - bins.data());
    for (int a = 0; a < nf; ++a) {
      cross_eta(a) += c_e * g[free_idx[a]] * g[kEfficiencyDrive];
      score(a, j) += psi * g[free_idx[a]];
      for (int c = 0; c < nf; ++c) hess(a, c) += c_e * g[free_idx[a]] * g[free_idx[c]];
    }
    if (leverage) {
      const auto kk = static_cast<Eigen::Index>(k);
      for (int a = 0; a < nf; ++a) grads(a, kk) = g[free_idx[a]];
      psis(kk) = psi;
      curvs(kk) = c_e;
    }
  }
  est->rms_torque = cnt[0] > 0 ? std::sqrt(ss[0] / cnt[0]) : kNaN;
  est->rms_power = cnt[1] > 0 ? std::sqrt(ss[1] / cnt[1]) / options.power_weight : kNaN;
  est->rms_position = cnt[2] > 0 ? std::sqrt(ss[2] / cnt[2]) : kNaN;
  est->power_weight = options.power_weight;
  const int m = static_cast<int>(w.eqs.size());
  if (!(nf > 0 && m > nf)) return;
  const Eigen::Index nb = score.cols();
  Eigen::MatrixXd meat = score * score.transpose();
  const Eigen::Index lag = std::min<Eigen::Index>(options.covariance_lag, nb - 1);
  for (Eigen::Index l = 1; l <= lag; ++l) {
    const double kernel = 1.0 - static_cast<double>(l) / static_cast<double>(lag + 1);
    const Eigen::MatrixXd cross = score.leftCols(nb - l) * score.rightCols(nb - l).transpose();
    meat += kernel * (cross + cross.transpose());
  }
  meat *= static_cast<double>(m) / static_cast<double>(m - nf);
  // Prior information enters both the curvature and (as independent pseudo-observations) the
  // score variance.
  for (int a = 0; a < nf; ++a) {
    const double sig = PriorSigma(model, options, eta, free_idx[a]);
    if (sig > 0.0) {
      hess(a, a) += 1.0 / (sig * sig);
      meat(a, a) += 1.0 / (sig * sig);
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hess);
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double floor = std::max(ev.maxCoeff(), 1e-300) * 1e-12;
  Eigen::VectorXd inv_ev(nf);
  for (int a = 0; a < nf; ++a) inv_ev(a) = ev(a) > floor ? 1.0 / ev(a) : 1.0 / floor;
  const Eigen::MatrixXd hinv =
      eig.eigenvectors() * inv_ev.asDiagonal() * eig.eigenvectors().transpose();
  Eigen::MatrixXd cov = hinv * meat * hinv;
  if (leverage) {
    // Leverage floor (HC3, the linearised leave-one-residual-out jackknife): where a few bins
    // carry a parameter's information, the fit draws its residuals there towards zero, by
    // (1 - h_k), and the kernel's cross terms of neighbouring high-leverage bins cancel (the
    // normal equations make the scores sum to zero), so the sandwich above falls below the
    // scatter. Each score is rescaled by 1 / (1 - h_k), h_k = c_e g_k^T H^-1 g_k, summed per bin
    // (white), and a parameter's sigma is the larger of the two (header).
    Eigen::MatrixXd score_hc = Eigen::MatrixXd::Zero(nf, nb);
    for (Eigen::Index k = 0; k < n_res; ++k) {
      const Eigen::VectorXd gk = grads.col(k);
      const double h = std::min(curvs(k) * gk.dot(hinv * gk), kMaxLeverage);
      const auto j = static_cast<Eigen::Index>(w.eq_bins[static_cast<std::size_t>(k)] - bins.data());
      score_hc.col(j) += (psis(k) / (1.0 - h)) * gk;
    }
    Eigen::MatrixXd meat_hc = score_hc * score_hc.transpose();
    for (int a = 0; a < nf; ++a) {
      const double sig = PriorSigma(model, options, eta, free_idx[a]);
      if (sig > 0.0) meat_hc(a, a) += 1.0 / (sig * sig);
    }
    const Eigen::MatrixXd cov_hc = hinv * meat_hc * hinv;
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(nf);
    for (int a = 0; a < nf; ++a) {
      if (cov_hc(a, a) > cov(a, a) && cov(a, a) > 0.0) scale(a) = std::sqrt(cov_hc(a, a) / cov(a, a));
    }
    cov = scale.asDiagonal() * cov * scale.asDiagonal();
  }
  if (eta.held_sigma > 0.0) {
    const Eigen::VectorXd sens = hinv * cross_eta;
    cov += eta.held_sigma * eta.held_sigma * sens * sens.transpose();
  }
  for (int a = 0; a < nf; ++a) {
    for (int c = 0; c < nf; ++c) {
      est->covariance[free_idx[a] * kNumParams + free_idx[c]] = cov(a, c);
    }
  }
  for (int a = 0; a < nf; ++a) est->sigma[free_idx[a]] = std::sqrt(std::max(cov(a, a), 0.0));
}

}  // namespace

const char* ParamName(int index) { return kParams[index].name; }
const char* ParamUnit(int index) { return kParams[index].unit; }
const char* ParamDescription(int index) { return kParams[index].description; }

bool WindowEstimatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(loss_scale > 0.0)) return fail("loss_scale must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(min_speed >= 0.0)) return fail("min_speed must be >= 0");
  if (!(min_moving_fraction >= 0.0 && min_moving_fraction <= 1.0))
    return fail("min_moving_fraction must be in [0, 1]");
  if (!(min_valid_fraction >= 0.0 && min_valid_fraction <= 1.0))
    return fail("min_valid_fraction must be in [0, 1]");
  if (!(min_position_range >= 0.0)) return fail("min_position_range must be >= 0");
  if (!(max_kappa_sigma > 0.0)) return fail("max_kappa_sigma must be > 0");
  if (!(min_direction_fraction >= 0.0 && min_direction_fraction <= 0.5))
    return fail("min_direction_fraction must be in [0, 0.5]");
  if (!(prior_resistance >= 0.0)) return fail("prior_resistance must be >= 0");
  if (!(prior_viscous >= 0.0)) return fail("prior_viscous must be >= 0");
  if (!(prior_inertia >= 0.0)) return fail("prior_inertia must be >= 0");
  if (!(prior_efficiency_drive >= 0.0)) return fail("prior_efficiency_drive must be >= 0");
  if (!(min_sigma_efficiency_drive > 0.0)) return fail("min_sigma_efficiency_drive must be > 0");
  if (covariance_lag < 0) return fail("covariance_lag must be >= 0");
  if (!(power_weight > 0.0)) return fail("power_weight must be > 0");
  return true;
}

ModelState WindowEstimate::State() const { return ToState(value.data()); }

WindowEstimate EstimateWindow(const ReducedModelParams& model, const ResidualScales& scales_in,
                              const WindowEstimatorOptions& options, const std::vector<Bin>& bins,
                              double limited_fraction, const EfficiencyEstimate* efficiency) {
  ResidualScales scales = scales_in;
  scales.power = scales_in.power / options.power_weight;
  WindowEstimate est;
  est.value.fill(kNaN);
  est.sigma.fill(kNaN);
  est.covariance.fill(kNaN);
  est.limited_fraction = limited_fraction;
  if (limited_fraction > 0.0) est.flags |= kFlagCurrentLimited;
  est.bins = static_cast<int>(bins.size());
  if (bins.empty()) {
    est.flags |= kFlagInsufficientData;
    return est;
  }
  est.t_start = bins.front().t;
  est.t_end = bins.back().t;
  if (std::any_of(bins.begin(), bins.end(), [](const Bin& b) { return b.ripple_aliased; })) {
    est.flags |= kFlagRippleAliased;
  }

  const Excitation x = CheckExcitation(model, options, bins);
  est.electrical_bins = x.valid_bins;
  est.flags |= x.flags;
  const EfficiencyPrior eta = MakeEfficiencyPrior(model, options, efficiency);
  est.efficiency_prior = eta.mean;
  est.efficiency_prior_sigma = eta.sigma > 0.0 ? eta.sigma : eta.held_sigma;
  WindowProblem w = SetUpProblem(model, options, bins, x, eta);
  if (static_cast<int>(w.constant.size()) < kNumParams && !w.eqs.empty()) {
    Solve(model, scales, options, eta, &w, &est);
  }
  Covariance(model, scales, options, bins, eta, w, &est);

  bool electrical = x.electrical;
  if (electrical && est.sigma[kKappa] > options.max_kappa_sigma) {
    electrical = false;
    est.flags |= kFlagLowExcitation;
  }
  est.electrical_identifiable = electrical;
  est.position_identifiable = x.position;
  for (int k = 0; k < kNumParams; ++k) {
    const bool is_position = k == kGain || k == kBias;
    const bool ok = is_position ? x.position : electrical;
    if (ok) est.value[k] = w.p[k];
    if (ok && w.IsConstant(k)) est.sigma[k] = 0.0;  // held at its nominal value (not estimated)
    if (!ok) est.sigma[k] = kNaN;
  }
  return est;
}

}  // namespace emaphm::diagnosis
