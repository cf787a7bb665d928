#include "emaphm/validation/rig_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace emaphm::validation {
namespace {

// Phase of sample k: 0 extension, 1 dwell, 2 retraction, -1 outside the segments.
int PhaseOf(const CycleSegments& s, std::size_t k) {
  if (k >= s.extension_begin && k < s.extension_end) return 0;
  if (k >= s.dwell_begin && k < s.dwell_end) return 1;
  if (k >= s.retraction_begin && k < s.retraction_end) return 2;
  return -1;
}

// Least squares with column scaling; returns false when rank deficient.
bool SolveLs(const Eigen::MatrixXd& a, const Eigen::VectorXd& y, Eigen::VectorXd* x) {
  Eigen::VectorXd scale = a.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j) {
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  }
  const Eigen::MatrixXd as = a * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(as);
  qr.setThreshold(1e-10);
  const bool ok = qr.rank() == as.cols();
  *x = qr.solve(y).cwiseQuotient(scale);
  return ok;
}

// Residual RMS per phase (E, D, R) of `res` over the sample indices `rows`.
void PhaseRms(const CycleSegments& s, const std::vector<std::size_t>& rows,
              const Eigen::VectorXd& res, double rms[3]) {
  double ss[3] = {0, 0, 0}, cnt[3] = {0, 0, 0};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int p = PhaseOf(s, rows[r]);
    ss[p] += res(Eigen::Index(r)) * res(Eigen::Index(r));
    cnt[p] += 1.0;
  }
  for (int p = 0; p < 3; ++p) rms[p] = cnt[p] > 0 ? std::sqrt(ss[p] / cnt[p]) : 0.0;
}

// The drive-current model (header); false if rank deficient.
bool FitCurrentModel(const RigCycle& c, const CycleSegments& s, const std::vector<double>& acc,
                     RigModelFit* fit) {
  const std::size_t n = c.size();
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < n; ++k) {
    if (PhaseOf(s, k) >= 0) rows.push_back(k);
  }
  // Stroke coordinate in [-1, 1] for the position-dependent friction terms (Legendre P1, P2).
  double lo = c.set_point[0], hi = lo;
  for (double v : c.set_point) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const auto xi = [&](std::size_t k) {
    return hi > lo ? 2.0 * (c.set_point[k] - lo) / (hi - lo) - 1.0 : 0.0;
  };
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), 8);
  Eigen::VectorXd y(Eigen::Index(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t k = rows[r];
    const int p = PhaseOf(s, k);
    a(Eigen::Index(r), p == 1 ? 0 : (p == 0 ? 1 : 2)) = 1.0;
    a(Eigen::Index(r), 3) = acc[k];
    if (p != 1) {
      const Eigen::Index col = p == 0 ? 4 : 6;
      const double u1 = xi(k);
      a(Eigen::Index(r), col) = u1;
      a(Eigen::Index(r), col + 1) = 0.5 * (3.0 * u1 * u1 - 1.0);
    }
    y(Eigen::Index(r)) = c.current[k];
  }
  Eigen::VectorXd x;
  const bool ok = SolveLs(a, y, &x);
  fit->hold_current = x(0);
  fit->friction_current = 0.5 * (x(1) + x(2)) - x(0);
  fit->load_current = 0.5 * (x(2) - x(1));
  fit->inertia = x(3);
  fit->friction_slope = 0.5 * (x(4) + x(6));
  fit->friction_curvature = 0.5 * (x(5) + x(7));
  fit->load_slope = 0.5 * (x(6) - x(4));
  fit->load_curvature = 0.5 * (x(7) - x(5));
  PhaseRms(s, rows, y - a * x, fit->current_rms);
  return ok;
}

// The tracking ARX model (header), over samples whose two predecessors are also in the
// segments; false if rank deficient.
bool FitTrackingModel(const RigCycle& c, const CycleSegments& s, const std::vector<double>& u,
                      const std::vector<double>& e, RigModelFit* fit) {
  const std::size_t n = c.size();
  std::vector<std::size_t> rows;
  for (std::size_t k = 2; k < n; ++k) {
    if (PhaseOf(s, k) >= 0 && PhaseOf(s, k - 1) >= 0 && PhaseOf(s, k - 2) >= 0) rows.push_back(k);
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(rows.size()), 6);
  Eigen::VectorXd z(Eigen::Index(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t k = rows[r];
    const int p = PhaseOf(s, k);
    const auto i = Eigen::Index(r);
    b(i, 0) = e[k - 1];
    b(i, 1) = e[k - 2];
    b(i, 2) = u[k];
    b(i, 3) = u[k - 1];
    if (p == 0) b(i, 4) = 1.0;
    if (p == 2) b(i, 5) = 1.0;
    z(i) = e[k];
  }
  Eigen::VectorXd w;
  const bool ok = SolveLs(b, z, &w);
  fit->a1 = w(0);
  fit->a2 = w(1);
  fit->b0 = w(2);
  fit->b1 = w(3);
  // Steady lag while moving: fixed point of the ARX model with u = 0.
  const double gain = 1.0 - w(0) - w(1);
  fit->lag_extension = std::abs(gain) > 1e-6 ? w(4) / gain : 0.0;
  fit->lag_retraction = std::abs(gain) > 1e-6 ? w(5) / gain : 0.0;
  PhaseRms(s, rows, z - b * w, fit->tracking_rms);
  return ok;
}

}  // namespace

std::vector<std::string> RigModelFeatureNames() {
  return {"hold_current",    "friction_current",   "load_current",    "inertia",
          "friction_slope",  "friction_curvature", "load_slope",      "load_curvature",
          "current_rms_ext", "current_rms_dwell",  "current_rms_ret", "track_a1",
          "track_a2",        "track_b0",           "track_b1",        "lag_extension",
          "lag_retraction",  "track_rms_ext",      "track_rms_dwell", "track_rms_ret"};
}

RigModelFit FitRigModel(const RigCycle& c, const CycleSegments& s) {
  RigModelFit fit;
  const std::size_t n = c.size();
  const double dt = (c.time[n - 1] - c.time[0]) / double(n - 1);
  // Commanded acceleration by central second difference.
  std::vector<double> acc(n, 0.0), u(n, 0.0), e(n);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    u[k] = c.set_point[k + 1] - 2.0 * c.set_point[k] + c.set_point[k - 1];
    acc[k] = u[k] / (dt * dt);
  }
  for (std::size_t k = 0; k < n; ++k) e[k] = c.set_point[k] - c.position[k];
  const bool current_ok = FitCurrentModel(c, s, acc, &fit);
  const bool tracking_ok = FitTrackingModel(c, s, u, e, &fit);
  fit.ok = current_ok && tracking_ok;
  return fit;
}

std::vector<double> RigModelFeatures(const RigModelFit& f) {
  return {f.hold_current,
          f.friction_current,
          f.load_current,
          f.inertia,
          f.friction_slope,
          f.friction_curvature,
          f.load_slope,
          f.load_curvature,
          f.current_rms[0],
          f.current_rms[1],
          f.current_rms[2],
          f.a1,
          f.a2,
          f.b0,
          f.b1,
          f.lag_extension,
          f.lag_retraction,
          f.tracking_rms[0],
          f.tracking_rms[1],
          f.tracking_rms[2]};
}

}  // namespace emaphm::validation
