#include "emaphm/diagnosis/mode_separation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

bool SeparationOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(min_force > 0.0)) return fail("separation.min_force must be > 0");
  if (min_flank_bins < 3) return fail("separation.min_flank_bins must be >= 3");
  if (!(min_play > 0.0)) return fail("separation.min_play must be > 0");
  if (!(jam_friction > 0.0)) return fail("separation.jam_friction must be > 0");
  if (!(bearing_wear_max >= jam_friction))
    return fail("separation.bearing_wear_max must be >= separation.jam_friction");
  if (!(kappa_memory >= 0.0)) return fail("separation.kappa_memory must be >= 0");
  if (!(stall_fraction >= 0.0 && stall_fraction <= 1.0))
    return fail("separation.stall_fraction must be in [0, 1]");
  if (!(stall_speed > 0.0)) return fail("separation.stall_speed must be > 0");
  if (!(stall_residual_memory >= 0.0))
    return fail("separation.stall_residual_memory must be >= 0");
  return true;
}

namespace {

// The flank fit's normal equations: at most 3 unknowns, on the stack.
using FlankMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using FlankVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

}  // namespace

double StallExcess(const ReducedModelParams& model, double force) {
  return 1.0 - (model.Scale() * std::fabs(force) / model.efficiency_drive + model.coulomb) /
                   model.TorqueCapacity();
}

bool IsStallWindow(double fraction, double excess, const SeparationOptions& o) {
  return o.stall_fraction > 0.0 && fraction >= o.stall_fraction && std::isfinite(excess) &&
         excess > o.jam_friction;
}

void StallEpisode::Update(bool stall_window, bool identified, bool residual_alarm, double excess,
                          int persistence, int residual_windows) {
  above = stall_window ? above + 1 : 0;
  below = !stall_window && identified ? below + 1 : 0;
  since_residual = residual_alarm ? 0 : std::min(since_residual + 1, 1 << 30);
  if (!active && above >= persistence) {
    active = true;
    unknown = since_residual <= residual_windows;
  }
  if (active && below >= persistence) active = false;
  if (!active && above == 0) peak = 0.0;
  if (stall_window) peak = std::max(peak, excess);
}

void EstimateStall(const Bin* bins, std::size_t n, const ReducedModelParams& model,
                   const SeparationOptions& options, FlankPlay* play) {
  int stalled = 0;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const Bin& b = bins[j];
    if (b.electrical_valid || b.ripple_aliased || !(std::fabs(b.w) < options.stall_speed)) continue;
    ++stalled;
    const double e = StallExcess(model, b.force);
    sum += e;
    sum2 += e * e;
  }
  play->stall_fraction = n > 0 ? static_cast<double>(stalled) / static_cast<double>(n) : 0.0;
  play->stall_excess = play->stall_excess_sigma = kNaN;
  if (stalled > 0) {
    const double m = sum / stalled;
    play->stall_excess = m;
    play->stall_excess_sigma = std::sqrt(std::max(sum2 / stalled - m * m, 0.0));
  }
}

FlankPlay EstimateFlankPlay(const Bin* bins, std::size_t n, const ReducedModelParams& model,
                            const SeparationOptions& options) {
  FlankPlay out;
  // Rows: bins with |F| >= F_min, not within 5 bins after a change of the loaded flank (the
  // play being crossed, the impact).
  constexpr int kSettleBins = 5;
  std::vector<std::array<double, 3>> rows;  // x_enc, -sgn(F)/2, y = x_LVDT - x_enc
  rows.reserve(n);
  const std::size_t n_end = std::min<std::size_t>(n, FlankPlay::kEndBins);
  double end = 0.0;
  for (std::size_t j = n - n_end; j < n; ++j) {
    end += (bins[j].x_meas - model.EncoderPosition(bins[j].theta, bins[j].force)) /
           static_cast<double>(n_end);
  }
  if (n_end > 0) out.end_offset = end;
  int flank = 0, since_change = kSettleBins;
  for (std::size_t j = 0; j < n; ++j) {
    const Bin& b = bins[j];
    const int f = b.force >= options.min_force ? 1 : b.force <= -options.min_force ? -1 : 0;
    if (f == 0) continue;
    if (flank != 0 && f != flank) since_change = 0;
    flank = f;
    if (since_change++ < kSettleBins) continue;
    const double xe = model.EncoderPosition(b.theta, b.force);
    rows.push_back({xe, -0.5 * f, b.x_meas - xe});
    if (f > 0) {
      ++out.bins_compression;
    } else {
      ++out.bins_tension;
    }
  }
  if (out.bins_compression < options.min_flank_bins ||
      out.bins_tension < options.min_flank_bins)
    return out;
  const double m = static_cast<double>(rows.size());
  double xm = 0.0;
  for (const auto& r : rows) xm += r[0] / m;
  double xvar = 0.0;
  for (const auto& r : rows) xvar += (r[0] - xm) * (r[0] - xm) / m;
  // Columns: 1, flank term, and the gain term (x_enc - mean) where the window moves enough to
  // determine it (1 mm rms).
  const int k = xvar > 1e-6 ? 3 : 2;
  FlankMatrix a = FlankMatrix::Zero(k, k);
  FlankVector rhs = FlankVector::Zero(k);
  auto col = [&](const std::array<double, 3>& r, int c) {
    return c == 0 ? 1.0 : c == 1 ? r[1] : r[0] - xm;
  };
  for (const auto& r : rows) {
    for (int i = 0; i < k; ++i) {
      rhs(i) += col(r, i) * r[2];
      for (int c = 0; c < k; ++c) a(i, c) += col(r, i) * col(r, c);
    }
  }
  const Eigen::FullPivLU<FlankMatrix> lu(a);
  if (!lu.isInvertible()) return out;
  const FlankVector p = lu.solve(rhs);
  const FlankMatrix inv = lu.inverse();
  double rss = 0.0, lag = 0.0, prev = 0.0;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    double fit = 0.0;
    for (int c = 0; c < k; ++c) fit += p(c) * col(rows[j], c);
    const double e = rows[j][2] - fit;
    rss += e * e;
    if (j > 0) lag += e * prev;
    prev = e;
  }
  const double dof = m - static_cast<double>(k);
  if (!(dof > 0.0)) return out;
  const double s2 = rss / dof;
  const double rho = rss > 0.0 ? std::clamp(lag / rss, 0.0, 0.95) : 0.0;
  out.play = p(1);
  out.sigma = std::sqrt(std::max(s2 * inv(1, 1) * (1.0 + rho) / (1.0 - rho), 0.0));
  return out;
}

ModeSeparator::ModeSeparator(const Thresholds& thresholds, const SeparationOptions& options,
                             const DetectionOptions& detection, double window_step,
                             double overlap)
    : th_(thresholds),
      opt_(options),
      det_(detection),
      h_play_(options.min_play),
      window_step_(window_step > 0.0 ? window_step : 1.0),
      overlap_(std::max(0, static_cast<int>(std::lround(overlap)))),
      residual_windows_(
          static_cast<int>(std::floor(options.stall_residual_memory / window_step_ + 1e-9))) {}

void ModeSeparator::ApplyBacklash(const FlankPlay& play, WindowDiagnosis* d) {
  const double v = play.play;
  d->severity[kModeBacklash] = v;
  d->severity_sigma[kModeBacklash] = play.sigma;
  d->confidence[kModeBacklash] = kNaN;
  const double z = th_.z;
  if (std::isfinite(v) && std::isfinite(play.sigma)) {
    // Decides against h where the window resolves it, otherwise only a play significant in
    // its own window (the detector's per-window rule).
    const double level = std::max(h_play_, z * play.sigma);
    d->severity_resolved[kModeBacklash] = z * play.sigma <= h_play_;
    d->play_exceed = v > level;
    play_above_ = d->play_exceed ? play_above_ + 1 : 0;
    play_below_ = v < det_.clear_ratio * h_play_ ? play_below_ + 1 : 0;
    if (!backlash_ && play_above_ >= det_.persistence) backlash_ = true;
    if (backlash_ && play_below_ >= det_.persistence) backlash_ = false;
    const double s = play.sigma > 0.0 ? play.sigma : h_play_;
    const double zc = (v - h_play_) / s;
    d->confidence[kModeBacklash] = zc < kConfidenceFloorZ ? 0.0 : NormalCdf(zc);
  }
  if (backlash_) {
    d->mode_active[kModeBacklash] = true;
    d->mode_active[kModePositionSensor] = false;  // the offset is the play's
    return;
  }
  // One-sided load: lost motion on the loaded flank moves x_LVDT - x_enc by -(b/2) sgn F, the
  // signals of a bias of that sign. Such an offset cannot be told from backlash. The offset is
  // the one the window ends with (a window straddling the step fits bias and gain between the
  // two levels); a gain alarm counts only with the residual alarm (a step in the window), so a
  // gain error stays position_sensor.
  const int flank = play.LoadedFlank(opt_.min_flank_bins);
  const double off = play.end_offset - th_.mean[kIndBias];
  const bool sensor_alarm = d->alarm[kIndBias] || d->alarm[kIndGain];
  if (!sensor_alarm) ambiguous_ = false;  // the episode ended
  if (d->mode_active[kModePositionSensor] && (d->alarm[kIndBias] || d->alarm[kIndResidual]) &&
      flank != 0 && std::abs(off) > det_.clear_ratio * th_.h[kIndBias] &&
      (off > 0.0 ? 1 : -1) == -flank) {
    ambiguous_ = true;  // for the rest of the episode
  }
  // Reported as the ambiguity group {position_sensor, backlash}: both modes active (the
  // maintenance action checks both), the position-sensor bias still detected and sized, the
  // backlash sized from the offset, b = 2 |offset|.
  if (ambiguous_ && d->mode_active[kModePositionSensor]) {
    d->mode_active[kModeBacklash] = true;
    if (std::isfinite(off)) d->severity[kModeBacklash] = 2.0 * std::abs(off);
  }
}

void ModeSeparator::ApplyPositionMisfit(const FlankPlay& play, WindowDiagnosis* d) {
  // A bias or gain fitted to a window that the position equation does not fit (residual alarm)
  // and that ends without an offset is the misfit of a transient (a jam's stick at a reversal,
  // lost motion crossed), not a sensor fault: unknown. A sensor step leaves the offset.
  if (!d->mode_active[kModePositionSensor] || !d->alarm[kIndResidual]) return;
  const double off = play.end_offset - th_.mean[kIndBias];
  if (std::isfinite(off) && std::abs(off) < th_.h[kIndBias]) {
    d->mode_active[kModePositionSensor] = false;
    d->mode_active[kModeUnknown] = true;
  }
}

void ModeSeparator::ApplyJam(const FlankPlay& play, WindowDiagnosis* d) {
  const double f = d->indicators.value[kIndFriction] - th_.mean[kIndFriction];
  // A winding episode in which a deciding window reads kappa significantly above 1 (d_w < -h_w)
  // is no loss of torque constant: within a window moving mostly one way, a force at the nut
  // reads as a kappa change whose sign follows the direction. Reported as unknown.
  {
    const double w = d->indicators.value[kIndWinding] - th_.mean[kIndWinding];
    const double sw = d->indicators.sigma[kIndWinding];
    const bool decides = std::isfinite(w) && std::isfinite(sw) &&
                         th_.z_window[kIndWinding] * sw <= th_.h[kIndWinding];
    since_kappa_high_ = decides && w < -th_.h[kIndWinding] ? 0 : since_kappa_high_ + 1;
    const double memory = opt_.kappa_memory / window_step_;
    if (!d->alarm[kIndWinding]) {
      kappa_high_ = false;
    } else if (static_cast<double>(since_kappa_high_) <= memory) {
      kappa_high_ = true;
    }
  }
  // An episode is a jam from its first window beyond what bearing wear reaches, and stays one
  // while the friction or the winding alarm it produces holds.
  // A stalled jam: the drive at its limit, the motor still, the load far from explaining it.
  // It ends when the actuator moves freely again: windows that are no stall and identify the
  // friction (a stalled actuator's windows identify nothing; its stall share dips where the
  // command reverses or the load actuator presses the held ram).
  const bool stall_window = IsStallWindow(play.stall_fraction, play.stall_excess, opt_);
  stall_.Update(stall_window, std::isfinite(f), d->alarm[kIndResidual], play.stall_excess,
                det_.persistence, residual_windows_);
  if (!d->alarm[kIndFriction] && !d->alarm[kIndWinding] && !stall_.active) {
    jam_ = false;
    jam_peak_ = 0.0;
    jam_age_ = 0;
  } else if (stall_.active ||
             (d->alarm[kIndFriction] && std::isfinite(f) && f > opt_.jam_friction)) {
    jam_ = true;
  }
  if (jam_) ++jam_age_;
  if (stall_.active && stall_window) {
    // A confirmed stall's excess is a lower bound of the resisting torque beyond the load: it is
    // held against the largest bearing wear as the friction's lower bound is.
    jam_peak_ = std::max(jam_peak_, play.stall_excess);
  }
  // The episode's friction beyond bearing wear only where it is significantly so: its lower
  // bound f - z s (z the detector's window level), against the design model's largest wear,
  // with s^2 = sigma_window^2 + sd_healthy^2: the unit's own friction is known only to the
  // healthy population's scatter (calibration), so the wear's size is not known better than
  // that. With the window's sigma alone (1e-4 at 30 %), a 30 % bearing wear read 0.3004 was
  // `jam` alone (bundled campaign, seed 13: 3 of 6 runs).
  // Only windows wholly after the step (they start after the end of the window that made the
  // episode a jam, `overlap` windows later): a window straddling a friction step trades it
  // against kappa and can overshoot (bundled campaign seed 13: a 30 % bearing wear read 0.3005
  // settled, but its straddling window made it `jam` alone at 0.75 s after the onset).
  if (jam_ && (overlap_ == 0 || jam_age_ > overlap_) && std::isfinite(f)) {
    const double sf = d->indicators.sigma[kIndFriction];
    const double sh = th_.stddev[kIndFriction];
    const double zf = th_.z_window[kIndFriction] > 0.0 ? th_.z_window[kIndFriction] : th_.z;
    const double s = std::sqrt((std::isfinite(sf) ? sf * sf : 0.0) + sh * sh);
    jam_peak_ = std::max(jam_peak_, f - zf * s);
  }
  d->severity[kModeJam] = d->severity[kModeBearingWear];
  d->severity_sigma[kModeJam] = d->severity_sigma[kModeBearingWear];
  d->severity_resolved[kModeJam] = d->severity_resolved[kModeBearingWear];
  d->confidence[kModeJam] = kNaN;
  if (std::isfinite(f)) {
    const double sw = d->indicators.sigma[kIndFriction];
    const double s = std::sqrt((std::isfinite(sw) ? sw * sw : 0.0) +
                               th_.stddev[kIndFriction] * th_.stddev[kIndFriction]);
    const double zc = s > 0.0 ? (f - opt_.jam_friction) / s : (f > opt_.jam_friction ? 1e9 : -1e9);
    d->confidence[kModeJam] = zc < kConfidenceFloorZ ? 0.0 : NormalCdf(zc);
  }
  if (stall_.active && !std::isfinite(f)) {
    // No fit: the jam's friction is at least the episode's largest stall excess, a bound
    // (sigma 0: the severity tracker takes it as it is), not an estimate.
    d->severity[kModeJam] = stall_.peak;
    d->severity_sigma[kModeJam] = 0.0;
    d->severity_resolved[kModeJam] = false;
    d->confidence[kModeJam] = 1.0;  // the drive at its limit and the motor still: no statistic
  }
  if (!jam_) {
    if (kappa_high_ && (d->mode_active[kModeWindingShort] || d->mode_active[kModeDemagnetization])) {
      d->mode_active[kModeWindingShort] = d->mode_active[kModeDemagnetization] = false;
      d->mode_active[kModeUnknown] = true;
      d->shorted_phase = -1;
    }
    return;
  }
  if (stall_.active && stall_.unknown) {
    // Stalled after an electrical misfit: the cause is not isolated.
    for (int m : {kModeBearingWear, kModeWindingShort, kModeDemagnetization, kModeJam}) {
      d->mode_active[m] = false;
    }
    d->mode_active[kModeUnknown] = true;
    d->shorted_phase = -1;
    return;
  }
  d->mode_active[kModeJam] = true;
  // The jam's own alarms: the kappa its quadrant-dependent torque and the current limit bias
  // (winding_short / demagnetization), its misfit (unknown), and its Coulomb torque
  // (bearing_wear) unless the friction is one a worn bearing can also reach: then the group
  // {bearing_wear, jam}.
  const bool group = jam_peak_ <= opt_.bearing_wear_max;
  for (int m : {kModeBearingWear, kModeWindingShort, kModeDemagnetization, kModeUnknown}) {
    if (m == kModeBearingWear && group) continue;
    d->mode_active[m] = false;
  }
  if (group) d->mode_active[kModeBearingWear] = d->alarm[kIndFriction];
  d->shorted_phase = -1;
}

void ModeSeparator::Apply(const FlankPlay& play, WindowDiagnosis* d) {
  if (opt_.backlash || opt_.jam) ApplyPositionMisfit(play, d);
  if (opt_.backlash) ApplyBacklash(play, d);
  if (opt_.jam) ApplyJam(play, d);
  d->mode_mask = 0;
  for (int m = 0; m < kNumModes; ++m) {
    if (d->mode_active[m]) d->mode_mask |= 1 << m;
  }
}

}  // namespace emaphm::diagnosis
