#pragma once
// Phase-current asymmetry of a window, and the isolation it allows (docs/diagnosis.md §4, §11
// "Demagnetisation and the shorted phase").
//
// The drive regulates the phase currents, so a shorted winding shows as an angle-dependent
// modulation of the current-vector magnitude |i| = sqrt(i_a^2 + i_b^2 + i_c^2), not as a missing
// phase; demagnetisation lowers the torque constant of all three phases alike and leaves the
// currents symmetric. Per sample k (not current-limited):
//   q_k   = |i|_k / M_k - 1,   M_k = mean of |i| over one electrical period centred on k: r the
//           smallest half-span with p |theta_{k+r} - theta_{k-r}| >= 2 pi, N = 2 pi 2r / (p
//           |theta_{k+r} - theta_{k-r}|) samples per period, M_k = (sum_{|j-k|<r} |i|_j + f
//           (|i|_{k-r} + |i|_{k+r})) / (2r - 1 + 2f), f = (N - 2r + 1) / 2 in [0, 1]
//           (r <= max_period / (2 dt); samples slower than that, or with M_k < min_current, are
//           skipped: there the modulation cannot be told from the mean; so are samples whose
//           period [k - r, k + r] holds a current-limited sample, whose clipped |i| biases M_k)
//   w_p,k = i_p,k^2 / |i|_k^2                                  phase share, sum_p w_p = 1
//   q_k   = sum_p beta_p w_p,k + alpha + e_k                   least squares over the window
// The shares sum to one, so only the centred coefficients beta_p - mean(beta) are defined; they
// are solved with x_k = (w_a - 1/3, w_b - 1/3, 1) (beta_c = 0) and then centred. Covariance:
// the autocorrelation-consistent (Newey-West) sandwich over the window's bins,
//   C = A^-1 S A^-1,  A = sum_k x_k x_k^T,  u_j = sum_{k in bin j} x_k (q_k - x_k^T c),
//   S = m/(m-3) [sum_j u_j u_j^T + sum_{l=1..L} (1 - l/(L+1)) sum_j (u_j u_{j+l}^T + u_{j+l}
//   u_j^T)]
// (m bins, L = covariance_lag bins). Statistic: a = -min_p beta_p (>= 0), sigma_a from C, and the
// phase with the lowest coefficient; on the simulator the lowest is the phase *preceding* the
// shorted one in the sequence a -> b -> c -> a (§11), so the shorted phase is the next one.
//
// Isolation only (never an alarm): over the windows of a confirmed winding alarm (the episode)
// the coefficients are accumulated (AsymmetryAccumulator: a_e, sigma_e). Once the episode holds
// `persistence` valid windows it is
//   asymmetric  a_e > h_a and a_e > z sigma_e  -> winding_short, the shorted phase named if
//               at least `phase_agreement` of the episode's individually significant windows
//               (a_w > z sigma_w) share the lowest phase of the accumulated coefficients
//   symmetric   a_e + z sigma_e < h_a          -> demagnetization
//   otherwise                                  -> winding_short, phase not identifiable; with
//               group_undecided and a_e < h_a, the group {winding_short, demagnetization}
// with h_a from the healthy calibration windows (SetAsymmetryThreshold) and z =
// PhaseAsymmetryOptions::z (stored with h_a in the calibration).

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "emaphm/diagnosis/detection.h"
#include "emaphm/diagnosis/reduced_model.h"

namespace emaphm::diagnosis {

struct PhaseAsymmetryOptions {
  bool enabled = false;      ///< config isolation.phase_asymmetry (off on board)
  double min_current = 0.5;  ///< [A] samples with a local mean |i| below this are skipped
  double max_period = 0.1;   ///< [s] longest electrical period used for the local mean
  int covariance_lag = 10;   ///< [bins] Bartlett bandwidth L
  int min_samples = 100;     ///< fewer usable samples in a window: not available
  /// [1] floor of h_a, the smallest asymmetry that names a short (engineering resolution: a
  /// 15 % short gives 0.05-0.3 on the simulator, healthy units 0.002-0.005)
  double min_threshold = 0.02;
  /// [1] normal quantile of the episode's decisions (3.09: one-sided 1e-3 per decision; an
  /// isolation, not an alarm, so no per-hour rate)
  double z = 3.09;
  /// [1] the shorted phase is named only if at least this fraction of the episode's windows
  /// whose own a exceeds z sigma have the same lowest phase (the pattern can rotate with the
  /// operating point; an inconsistent episode reports the phase as not identifiable)
  double phase_agreement = 0.8;
  /// skip a sample whose electrical period holds a current-limited sample (the clipped |i| biases
  /// the period's mean M_k and reads as an asymmetry); false: only the limited samples are skipped
  bool skip_limited_periods = true;
  /// an undecided episode whose asymmetry estimate is below h_a is reported as the group
  /// {winding_short, demagnetization} instead of winding_short (phase not identifiable)
  bool group_undecided = false;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Sufficient statistics of one bin: A_j = sum x x^T (upper triangle a00 a01 a02 a11 a12 a22),
/// b_j = sum x q, n_j samples.
struct PhaseBinStats {
  std::array<double, 6> xx{};
  std::array<double, 3> xq{};
  int n = 0;
};

/// The bin statistics of a whole run (bins of `bin_samples` samples from sample 0, as MakeBins).
/// Empty when the run has no phase currents (SampleData::phase_current empty).
[[nodiscard]] std::vector<PhaseBinStats> PhaseAsymmetryBins(const SampleData& data,
                                                            std::size_t bin_samples, int pole_pairs,
                                                            const PhaseAsymmetryOptions& options);

/// A window's asymmetry.
struct PhaseAsymmetry {
  static constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();
  bool valid = false;
  /// [1] centred beta_a, beta_b, beta_c and their one-sigma uncertainty (NaN: not computed)
  std::array<double, 3> coefficient{kNaNValue, kNaNValue, kNaNValue};
  std::array<double, 3> sigma{kNaNValue, kNaNValue, kNaNValue};
  double statistic = kNaNValue;        ///< [1] a = -min_p beta_p
  double statistic_sigma = kNaNValue;  ///< [1]
  int lowest_phase = -1;               ///< 0 a, 1 b, 2 c
  int samples = 0;
};

/// The asymmetry over bins [first, first + count) (allocation-free).
[[nodiscard]] PhaseAsymmetry EstimatePhaseAsymmetry(const PhaseBinStats* bins, std::size_t count,
                                                    const PhaseAsymmetryOptions& options);

/// Information-weighted mean of the centred coefficients over a sequence of windows,
///   beta_p = sum_w beta_p,w / sigma_p,w^2 / I_p,  I_p = sum_w 1 / sigma_p,w^2,
///   sigma_p = sqrt(r / I_p),  r = window length / step
/// (overlapping windows share their samples: r windows see each one, so the information is
/// counted r times), and its statistic a = -min_p beta_p with sigma of that phase.
class AsymmetryAccumulator {
 public:
  explicit AsymmetryAccumulator(double overlap) : overlap_(overlap) {}
  void Add(const PhaseAsymmetry& a);
  void Reset();
  [[nodiscard]] int windows() const { return windows_; }
  /// The accumulated asymmetry (valid once a window was added).
  [[nodiscard]] PhaseAsymmetry Mean() const;

 private:
  double overlap_;
  int windows_ = 0, samples_ = 0;
  std::array<double, 3> weighted_{}, information_{};
};

/// The asymmetry level that separates a short from a symmetric unit:
///   h_a = max(min_threshold, max_margin (a_healthy + z sigma_healthy)),
/// a_healthy, sigma_healthy accumulated over all healthy calibration windows (the healthy unit's
/// own systematic asymmetry and its uncertainty).
struct AsymmetryThreshold {
  int windows = 0;                 ///< healthy windows with a valid statistic
  double healthy_statistic = 0.0;  ///< a_healthy [1]
  double healthy_sigma = 0.0;      ///< [1]
  double h = 0.0;                  ///< 0: not calibrated (the statistic is not used)
  double z = 0.0;                  ///< quantile of the episode's decisions (options' z)
};
[[nodiscard]] AsymmetryThreshold SetAsymmetryThreshold(const PhaseAsymmetry& healthy, int windows,
                                                       double z, double max_margin,
                                                       double min_threshold);

/// Per-episode classification of a confirmed winding alarm (rules above). Apply() rewrites the
/// window's modes: winding_short -> demagnetization (severity 1 - kappa = d_w / 3, the fraction
/// of the magnet flux lost), or sets WindowDiagnosis::shorted_phase (-1: not identifiable).
/// Without a calibrated threshold (h = 0) every window is undecided.
class WindingIsolator {
 public:
  WindingIsolator(AsymmetryThreshold threshold, int persistence, double overlap,
                  double phase_agreement = 0.8, bool group_undecided = false)
      : th_(threshold),
        persistence_(persistence),
        agreement_(phase_agreement),
        group_undecided_(group_undecided),
        episode_(overlap) {}
  void Apply(const PhaseAsymmetry& a, WindowDiagnosis* d);

 private:
  AsymmetryThreshold th_;
  int persistence_;
  double agreement_;
  bool group_undecided_;
  AsymmetryAccumulator episode_;
  std::array<int, 3> votes_{};  ///< lowest phase of the individually significant windows
};

/// Phase name "a", "b", "c" (or "" for -1).
[[nodiscard]] const char* PhaseName(int phase);

}  // namespace emaphm::diagnosis
