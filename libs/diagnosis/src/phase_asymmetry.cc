#include "emaphm/diagnosis/phase_asymmetry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

namespace {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 Unpack(const std::array<double, 6>& u) {
  return {{{u[0], u[1], u[2]}, {u[1], u[3], u[4]}, {u[2], u[4], u[5]}}};
}

// Inverse of a symmetric 3x3 matrix by cofactors; false if singular relative to its scale.
bool Invert(const Mat3& m, Mat3* inv) {
  const double c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
  const double c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
  const double c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
  const double det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
  const double scale = std::abs(m[0][0] * m[1][1] * m[2][2]);
  if (!(std::abs(det) > 1e-12 * scale) || !std::isfinite(det)) return false;
  const double id = 1.0 / det;
  (*inv)[0] = {c00 * id, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * id,
               (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * id};
  (*inv)[1] = {c01 * id, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * id,
               (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * id};
  (*inv)[2] = {c02 * id, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * id,
               (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * id};
  return true;
}

Vec3 Times(const Mat3& m, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i) r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
  return r;
}

// Score u_j = b_j - A_j c of one bin.
Vec3 Score(const PhaseBinStats& b, const Vec3& c) {
  const Vec3 ac = Times(Unpack(b.xx), c);
  return {b.xq[0] - ac[0], b.xq[1] - ac[1], b.xq[2] - ac[2]};
}

}  // namespace

bool PhaseAsymmetryOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(min_current > 0.0)) return fail("isolation.min_current must be > 0");
  if (!(max_period > 0.0)) return fail("isolation.max_period must be > 0");
  if (covariance_lag < 0) return fail("isolation.covariance_lag must be >= 0");
  if (min_samples < 10) return fail("isolation.min_samples must be >= 10");
  if (!(min_threshold > 0.0)) return fail("isolation.min_threshold must be > 0");
  if (!(z > 0.0)) return fail("isolation.z must be > 0");
  if (!(phase_agreement >= 0.5 && phase_agreement <= 1.0)) {
    return fail("isolation.phase_agreement must be in [0.5, 1]");
  }
  return true;
}

std::vector<PhaseBinStats> PhaseAsymmetryBins(const SampleData& d, std::size_t bin_samples,
                                              int pole_pairs, const PhaseAsymmetryOptions& o) {
  std::vector<PhaseBinStats> bins;
  const std::size_t n = d.size();
  if (bin_samples < 1 || n < 3 || d.phase_current[0].size() != n) return bins;
  bins.resize(n / bin_samples);
  std::vector<double> mag(n), prefix(n + 1, 0.0);
  std::vector<int> limited_prefix(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double ia = d.phase_current[0][k], ib = d.phase_current[1][k], ic = d.phase_current[2][k];
    mag[k] = std::sqrt(ia * ia + ib * ib + ic * ic);
    prefix[k + 1] = prefix[k] + mag[k];
    limited_prefix[k + 1] = limited_prefix[k] + (d.limited[k] != 0 ? 1 : 0);
  }
  const double dt = (d.t.back() - d.t.front()) / static_cast<double>(n - 1);
  const auto r_max = static_cast<std::size_t>(std::max(1.0, std::floor(0.5 * o.max_period / dt)));
  const double period = 2.0 * std::numbers::pi / std::max(1, pole_pairs);  // [rad] mechanical
  for (std::size_t k = 1; k + 1 < n && k / bin_samples < bins.size(); ++k) {
    if (d.limited[k] != 0 || !(mag[k] > 0.0)) continue;
    std::size_t r = 1;
    while (r <= r_max && r <= k && k + r < n &&
           std::abs(d.theta[k + r] - d.theta[k - r]) < period) {
      ++r;
    }
    if (r > r_max || r > k || k + r >= n) continue;  // slower than max_period, or at the ends
    // A current-limited sample inside the period clips |i| there, so M_k is not the mean the
    // modulation is measured against: skip (options.skip_limited_periods).
    if (o.skip_limited_periods && limited_prefix[k + r + 1] - limited_prefix[k - r] > 0) continue;
    // Mean over exactly one period: the 2r - 1 inner samples and the two end samples with the
    // weight f that completes N = 2 pi / (angle per sample) samples, f = (N - (2r - 1)) / 2.
    const double per_sample =
        std::abs(d.theta[k + r] - d.theta[k - r]) / static_cast<double>(2 * r);
    const double samples_per_period = period / per_sample;
    const double f =
        std::clamp(0.5 * (samples_per_period - static_cast<double>(2 * r - 1)), 0.0, 1.0);
    const double mean = (prefix[k + r] - prefix[k - r + 1] + f * (mag[k - r] + mag[k + r])) /
                        (static_cast<double>(2 * r - 1) + 2.0 * f);
    if (!(mean >= o.min_current)) continue;
    const double q = mag[k] / mean - 1.0;
    const double n2 = mag[k] * mag[k];
    const Vec3 x = {d.phase_current[0][k] * d.phase_current[0][k] / n2 - 1.0 / 3.0,
                    d.phase_current[1][k] * d.phase_current[1][k] / n2 - 1.0 / 3.0, 1.0};
    PhaseBinStats& b = bins[k / bin_samples];
    b.xx[0] += x[0] * x[0];
    b.xx[1] += x[0] * x[1];
    b.xx[2] += x[0];
    b.xx[3] += x[1] * x[1];
    b.xx[4] += x[1];
    b.xx[5] += 1.0;
    for (int i = 0; i < 3; ++i) b.xq[i] += x[i] * q;
    ++b.n;
  }
  return bins;
}

PhaseAsymmetry EstimatePhaseAsymmetry(const PhaseBinStats* bins, std::size_t count,
                                      const PhaseAsymmetryOptions& o) {
  PhaseAsymmetry out;
  out.coefficient.fill(kNaN);
  out.sigma.fill(kNaN);
  out.statistic = out.statistic_sigma = kNaN;
  std::array<double, 6> xx{};
  Vec3 xq{};
  int m = 0;  // bins with samples
  for (std::size_t j = 0; j < count; ++j) {
    for (int i = 0; i < 6; ++i) xx[i] += bins[j].xx[i];
    for (int i = 0; i < 3; ++i) xq[i] += bins[j].xq[i];
    out.samples += bins[j].n;
    m += bins[j].n > 0 ? 1 : 0;
  }
  Mat3 ainv{};
  if (out.samples < o.min_samples || m <= 3 || !Invert(Unpack(xx), &ainv)) return out;
  const Vec3 c = Times(ainv, xq);
  // Newey-West S over the bins (empty bins have zero score and keep the lag spacing in time).
  Mat3 s{};
  const auto lag = static_cast<std::size_t>(o.covariance_lag);
  for (std::size_t j = 0; j < count; ++j) {
    if (bins[j].n == 0) continue;
    const Vec3 u = Score(bins[j], c);
    for (std::size_t l = 0; l <= lag && j + l < count; ++l) {
      if (bins[j + l].n == 0) continue;
      const Vec3 v = l == 0 ? u : Score(bins[j + l], c);
      const double w = l == 0 ? 1.0 : 1.0 - static_cast<double>(l) / static_cast<double>(lag + 1);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b)
          s[a][b] += w * (l == 0 ? u[a] * v[b] : u[a] * v[b] + v[a] * u[b]);
      }
    }
  }
  const double dof = static_cast<double>(m) / static_cast<double>(m - 3);
  Mat3 cov{};  // A^-1 S A^-1 (only the (w_a, w_b) block is used)
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) sum += ainv[a][i] * s[i][j] * ainv[j][b];
      }
      cov[a][b] = dof * sum;
    }
  }
  // Centring beta = (c_a, c_b, 0) - mean: beta = T (c_a, c_b), T rows (2, -1)/3, (-1, 2)/3, (-1,
  // -1)/3.
  const std::array<std::array<double, 2>, 3> t = {
      {{2.0 / 3.0, -1.0 / 3.0}, {-1.0 / 3.0, 2.0 / 3.0}, {-1.0 / 3.0, -1.0 / 3.0}}};
  for (int p = 0; p < 3; ++p) {
    out.coefficient[p] = t[p][0] * c[0] + t[p][1] * c[1];
    const double var = t[p][0] * t[p][0] * cov[0][0] + 2.0 * t[p][0] * t[p][1] * cov[0][1] +
                       t[p][1] * t[p][1] * cov[1][1];
    out.sigma[p] = std::sqrt(std::max(var, 0.0));
  }
  out.lowest_phase = static_cast<int>(
      std::min_element(out.coefficient.begin(), out.coefficient.end()) - out.coefficient.begin());
  out.statistic = -out.coefficient[out.lowest_phase];
  out.statistic_sigma = out.sigma[out.lowest_phase];
  out.valid = std::isfinite(out.statistic) && out.statistic_sigma > 0.0;
  return out;
}

void AsymmetryAccumulator::Add(const PhaseAsymmetry& a) {
  if (!a.valid) return;
  for (int p = 0; p < 3; ++p) {
    if (!(a.sigma[p] > 0.0)) return;
  }
  for (int p = 0; p < 3; ++p) {
    const double info = 1.0 / (a.sigma[p] * a.sigma[p]);
    weighted_[p] += info * a.coefficient[p];
    information_[p] += info;
  }
  ++windows_;
  samples_ += a.samples;
}

void AsymmetryAccumulator::Reset() {
  windows_ = samples_ = 0;
  weighted_.fill(0.0);
  information_.fill(0.0);
}

PhaseAsymmetry AsymmetryAccumulator::Mean() const {
  PhaseAsymmetry m;
  if (windows_ == 0) return m;
  for (int p = 0; p < 3; ++p) {
    m.coefficient[p] = weighted_[p] / information_[p];
    m.sigma[p] = std::sqrt(std::max(overlap_, 1.0) / information_[p]);
  }
  m.lowest_phase = static_cast<int>(std::min_element(m.coefficient.begin(), m.coefficient.end()) -
                                    m.coefficient.begin());
  m.statistic = -m.coefficient[m.lowest_phase];
  m.statistic_sigma = m.sigma[m.lowest_phase];
  m.samples = samples_;
  m.valid = true;
  return m;
}

AsymmetryThreshold SetAsymmetryThreshold(const PhaseAsymmetry& healthy, int windows, double z,
                                         double max_margin, double min_threshold) {
  AsymmetryThreshold th;
  th.windows = windows;
  th.z = z;
  if (!healthy.valid || windows < 2) return th;  // not calibrated: h = 0 (unused)
  th.healthy_statistic = healthy.statistic;
  th.healthy_sigma = healthy.statistic_sigma;
  th.h = std::max(min_threshold, max_margin * (healthy.statistic + z * healthy.statistic_sigma));
  return th;
}

void WindingIsolator::Apply(const PhaseAsymmetry& a, WindowDiagnosis* d) {
  d->shorted_phase = -1;
  if (!d->mode_active[kModeWindingShort]) {  // no winding alarm: a new episode starts next time
    episode_.Reset();
    votes_.fill(0);
    return;
  }
  if (!(th_.h > 0.0)) return;
  episode_.Add(a);
  if (a.valid && a.lowest_phase >= 0 && a.statistic > th_.z * a.statistic_sigma) {
    ++votes_[a.lowest_phase];
  }
  if (episode_.windows() < persistence_) return;
  const PhaseAsymmetry e = episode_.Mean();
  if (e.statistic > th_.h && e.statistic > th_.z * e.statistic_sigma) {
    const int votes = votes_[0] + votes_[1] + votes_[2];
    if (votes > 0 && votes_[e.lowest_phase] >= agreement_ * votes) {
      d->shorted_phase = (e.lowest_phase + 1) % 3;  // the lowest precedes the shorted phase
    }
  } else if (e.statistic + th_.z * e.statistic_sigma < th_.h) {
    d->mode_active[kModeWindingShort] = false;
    d->mode_active[kModeDemagnetization] = true;
    d->mode_mask = (d->mode_mask & ~(1 << kModeWindingShort)) | (1 << kModeDemagnetization);
  } else if (group_undecided_ && e.statistic < th_.h) {
    // Undecided, and the estimate itself is below the short level: the signals cannot yet tell
    // a short from a flux loss, so both are reported (the ambiguity group).
    d->mode_active[kModeDemagnetization] = true;
    d->mode_mask |= 1 << kModeDemagnetization;
  }
}

const char* PhaseName(int phase) {
  static const char* const k[3] = {"a", "b", "c"};
  return phase >= 0 && phase < 3 ? k[phase] : "";
}

}  // namespace emaphm::diagnosis
