#include "emaphm/diagnosis/onboard_monitor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "emaphm/core/error.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

namespace {

// InputError at `dotted_key` of the config file (at its deepest present parent if absent).
[[noreturn]] void ConfigError(const DiagnosisConfig& config, std::string_view dotted_key,
                              const std::string& message) {
  SourceMark mark{config.source, 0, 0};
  if (!config.source.empty()) {
    yaml::Node node = yaml::Node::LoadFile(config.source);
    mark = node.mark();
    std::string_view rest = dotted_key;
    while (!rest.empty()) {
      const std::size_t dot = rest.find('.');
      const auto child = node.Optional(rest.substr(0, dot));
      if (!child) break;
      node = *child;
      mark = node.mark();
      rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
    }
  }
  throw InputError(mark, std::string(dotted_key), message);
}

}  // namespace

OnboardModel MakeOnboardModel(const DiagnosisConfig& config, const Calibration& calibration,
                              double sample_rate) {
  const DiagnosisOptions& o = config.options;
  if (!(sample_rate > 0.0 && std::isfinite(sample_rate))) {
    throw InputError(
        fmt::format("sample rate must be a positive number of Hz (got {})", sample_rate));
  }
  if (!o.run_recursive) {
    ConfigError(config, "recursive.enabled",
                "the on-board monitor is built on the recursive estimator, the only estimator "
                "with a recursive (per-sample) form; set 'recursive.enabled: true'");
  }
  OnboardModel m;
  m.model = calibration.model;
  m.scales = calibration.scales;
  m.recursive = o.recursive;
  m.thresholds = calibration.thresholds;
  // The per-window significance gate's z is calibrated on the window estimator's sigmas; the
  // recursive estimate's sigma (forgetting-based) is another quantity, so the on-board path
  // decides in every identifiable check (docs/codegen.md).
  m.thresholds.z_window.fill(0.0);
  m.detection = o.detection;
  // The common-onset rule reasons about the window estimator's direction contrast; the
  // recursive estimate forgets over seconds and has no windows to hold (docs/codegen.md).
  m.detection.common_onset = 0.0;
  m.detection.friction_change_ratio = 0.0;  // not in the generated C either
  // Sequential confirmation weighs an exceedance by the window's own level (z_window sigma),
  // which the on-board path does not use: it counts exceedances (docs/codegen.md).
  m.detection.sequential = false;
  m.current_method = o.extract.current_method;
  m.back_emf = o.extract.back_emf;
  m.pole_pairs = o.extract.pole_pairs;
  m.angle_offset = o.extract.angle_offset;
  m.homing_time = o.extract.position_reference == PositionReference::kRunStart
                      ? o.extract.position_reference_time
                      : 0.0;
  m.max_kappa_sigma = o.estimator.max_kappa_sigma;
  m.power_weight = o.estimator.power_weight;
  m.settle_time = 2.0 * o.recursive.forgetting_time;
  m.sample_rate = sample_rate;
  // The layout of MakeLayout (layout.h) at the nominal step dt = 1 / sample_rate.
  const double dt = 1.0 / sample_rate;
  const long long bin = std::max(1LL, std::llround(o.window.bin / dt));
  const double bin_s = static_cast<double>(bin) * dt;
  const long long window = std::max(4LL, std::llround(o.window.length / bin_s));
  const long long step = std::max(1LL, std::llround(o.window.step / bin_s));
  if (window % step != 0 || window / step > 64) {
    ConfigError(config, "window.step",
                fmt::format("the monitor's residual window is a whole number (1 to 64) of "
                            "checks: window.length ({} bins) must be a multiple of window.step "
                            "({} bins) at {} Hz",
                            window, step, sample_rate));
  }
  m.bin_samples = static_cast<int>(bin);
  m.step_bins = static_cast<int>(step);
  m.window_blocks = static_cast<int>(window / step);
  if (o.separation.jam) {
    m.separation = o.separation;
    const double check_s = static_cast<double>(step) * bin_s;
    m.stall_residual_checks =
        static_cast<int>(std::floor(o.separation.stall_residual_memory / check_s + 1e-9));
  }
  return m;
}

OnboardMonitor::OnboardMonitor(const OnboardModel& model)
    : m_(model),
      model_(model.model),
      rls_(model.model, model.scales, model.recursive),
      detector_(model.thresholds, model.detection) {
  for (auto* v : {&pair_.t, &pair_.theta, &pair_.x_meas, &pair_.i_eq, &pair_.sum_i2, &pair_.power,
                  &pair_.temperature, &pair_.force}) {
    v->assign(2, 0.0);
  }
  pair_.limited.assign(2, 0);
  homed_ = !(m_.homing_time > 0.0);
  out_.diagnosis.indicators.value.fill(kNaN);
  out_.diagnosis.indicators.sigma.fill(kNaN);
  out_.diagnosis.confidence.fill(kNaN);
  out_.diagnosis.severity.fill(kNaN);
  out_.diagnosis.severity_sigma.fill(kNaN);
  out_.theta = rls_.theta();
  for (int i = 0; i < kRlsNumParams; ++i) out_.sigma[i] = rls_.Sigma(i);
}

MonitorSample MonitorSampleAt(const TimeSeries& ts, const SignalNames& n, std::size_t k) {
  const auto value = [&](const std::string& name) {
    const Channel* c = ts.Find(name);
    EMAPHM_CHECK(c != nullptr, "on-board monitor: the run has no channel " + name);
    return c->values[k];
  };
  MonitorSample s;
  s.t = ts.time()[k];
  s.ram_position = value(n.ram_position);
  s.motor_angle = value(n.motor_angle);
  for (int p = 0; p < 3; ++p) s.phase_current[p] = value(n.phase_current[p]);
  s.bus_voltage = value(n.bus_voltage);
  s.bus_current = value(n.bus_current);
  s.winding_temperature = value(n.winding_temperature);
  s.load_force = value(n.load_force);
  s.current_command = value(n.current_command);
  const Channel* lim = ts.Find(n.current_limited);
  s.current_limited = lim != nullptr ? lim->values[k] : 0.0;
  return s;
}

const MonitorOutput& OnboardMonitor::Step(const MonitorSample& s) {
  out_.updated = false;
  const double in[] = {s.t,
                       s.ram_position,
                       s.motor_angle,
                       s.phase_current[0],
                       s.phase_current[1],
                       s.phase_current[2],
                       s.bus_voltage,
                       s.bus_current,
                       s.winding_temperature,
                       s.load_force,
                       s.current_command,
                       s.current_limited};
  for (double v : in) {
    if (!std::isfinite(v)) {
      ++skipped_;
      return out_;
    }
  }
  // Reduced signals, as ExtractSamples forms them.
  const double ia = s.phase_current[0], ib = s.phase_current[1], ic = s.phase_current[2];
  const double sum_i2 = ia * ia + ib * ib + ic * ic;
  double i_eq = 0.0;
  if (m_.current_method == CurrentMethod::kAngle) {
    const double th = m_.pole_pairs * s.motor_angle + m_.angle_offset;
    const double c = m_.back_emf == BackEmfShape::kSinusoidal ? 1.5 : 2.0;
    i_eq = (BackEmfShapeValue(m_.back_emf, th) * ia +
            BackEmfShapeValue(m_.back_emf, th - kPhaseShift) * ib +
            BackEmfShapeValue(m_.back_emf, th - 2.0 * kPhaseShift) * ic) /
           c;
  } else {
    i_eq = (s.current_command < 0.0 ? -1.0 : 1.0) * std::sqrt(0.5 * sum_i2);
  }
  if (!homed_) {  // RunStartPositionOffset, causally
    if (home_n_ == 0) home_t_end_ = s.t + m_.homing_time;
    if (home_n_ == 0 || s.t <= home_t_end_) {
      home_sum_ += s.ram_position - model_.Scale() * s.motor_angle + model_.compliance * s.load_force;
      ++home_n_;
      return out_;
    }
    model_.position_offset = home_sum_ / static_cast<double>(home_n_);
    rls_ = RecursiveEstimator(model_, m_.scales, m_.recursive);
    homed_ = true;
  }
  const std::size_t k = processed_ == 0 ? 0 : 1;
  if (processed_ >= 2) {  // the previous sample moves to slot 0
    pair_.t[0] = pair_.t[1];
    pair_.theta[0] = pair_.theta[1];
    pair_.x_meas[0] = pair_.x_meas[1];
    pair_.i_eq[0] = pair_.i_eq[1];
    pair_.sum_i2[0] = pair_.sum_i2[1];
    pair_.power[0] = pair_.power[1];
    pair_.temperature[0] = pair_.temperature[1];
    pair_.force[0] = pair_.force[1];
    pair_.limited[0] = pair_.limited[1];
  }
  pair_.t[k] = s.t;
  pair_.theta[k] = s.motor_angle;
  pair_.x_meas[k] = s.ram_position;
  pair_.i_eq[k] = i_eq;
  pair_.sum_i2[k] = sum_i2;
  pair_.power[k] = s.bus_voltage * s.bus_current;
  pair_.temperature[k] = s.winding_temperature;
  pair_.force[k] = s.load_force;
  pair_.limited[k] = s.current_limited > 0.5 ? 1 : 0;
  if (processed_ == 0) t_settled_ = s.t + m_.settle_time;
  rls_.Update(pair_, k);
  ++processed_;
  out_.theta = rls_.theta();
  for (int i = 0; i < kRlsNumParams; ++i) out_.sigma[i] = rls_.Sigma(i);

  const double vals[] = {i_eq,         sum_i2,        pair_.power[k], s.winding_temperature,
                         s.load_force, s.motor_angle, s.ram_position};
  for (std::size_t j = 0; j < acc_.size(); ++j) acc_[j] += vals[j];
  acc_limited_ = acc_limited_ || pair_.limited[k] != 0;
  if (++acc_n_ == m_.bin_samples) {
    Bin();
    if (bins_ % static_cast<std::size_t>(m_.step_bins) == 0) Check(s.t);
  }
  return out_;
}

void OnboardMonitor::Bin() {
  const double t = pair_.t[processed_ == 1 ? 0 : 1], theta = pair_.theta[processed_ == 1 ? 0 : 1];
  const double inv = 1.0 / static_cast<double>(m_.bin_samples);
  diagnosis::Bin b;
  b.i_eq = acc_[0] * inv;
  b.sum_i2 = acc_[1] * inv;
  b.power = acc_[2] * inv;
  b.temperature = acc_[3] * inv;
  b.force = acc_[4] * inv;
  b.theta = acc_[5] * inv;
  b.x_meas = acc_[6] * inv;
  b.electrical_valid = !acc_limited_;
  if (bins_ >= 1) {
    b.w = (theta - prev_theta_) / (t - prev_t_);
    b.dw = (b.w - prev_w_) / (t - prev_t_);
    if (m_.separation.stall_fraction > 0.0 && !b.electrical_valid &&
        std::abs(b.w) < m_.separation.stall_speed) {
      // EstimateStall (mode_separation.cc), bin by bin.
      ++blk_stall_n_;
      blk_stall_sum_ += StallExcess(model_, b.force);
    }
  }
  if (bins_ >= 2) {
    const auto& th = rls_.theta();
    ModelState st = NominalState(model_);
    st.kappa = th[kRlsKappa];
    st.coulomb = model_.coulomb + th[kRlsCoulombExcess];
    st.gain = th[kRlsGain];
    st.bias = th[kRlsBias];
    auto add = [this](int eq, double r) {
      blk_sq_[eq] += r * r;
      ++blk_n_[eq];
    };
    if (b.electrical_valid && std::abs(b.w) > m_.recursive.min_speed) {
      add(0, TorqueResidual(model_, st, b) / m_.scales.torque);
    }
    if (b.electrical_valid) add(1, PowerResidual(model_, st, b) / m_.scales.power);
    add(2, PositionResidual(model_, st, b) / m_.scales.position);
  }
  prev_t_ = t;
  prev_theta_ = theta;
  prev_w_ = b.w;
  ++bins_;
  acc_.fill(0.0);
  acc_n_ = 0;
  acc_limited_ = false;
}

void OnboardMonitor::Check(double t) {
  const std::size_t slot = blocks_ % static_cast<std::size_t>(m_.window_blocks);
  ring_sq_[slot] = blk_sq_;
  ring_n_[slot] = blk_n_;
  ring_stall_n_[slot] = blk_stall_n_;
  ring_stall_sum_[slot] = blk_stall_sum_;
  blk_sq_.fill(0.0);
  blk_n_.fill(0);
  blk_stall_n_ = 0;
  blk_stall_sum_ = 0.0;
  ++blocks_;
  std::array<double, 3> rms = {kNaN, kNaN, kNaN};
  const bool settled = t >= t_settled_;
  if (settled && blocks_ >= static_cast<std::size_t>(m_.window_blocks)) {
    for (int eq = 0; eq < 3; ++eq) {
      double sq = 0.0;
      int n = 0;
      for (int j = 0; j < m_.window_blocks; ++j) {
        sq += ring_sq_[j][eq];
        n += ring_n_[j][eq];
      }
      if (n > 0) rms[eq] = std::sqrt(sq / n);
    }
  }
  WindowEstimate e;
  e.t_end = t;
  e.value.fill(kNaN);
  e.sigma.fill(kNaN);
  const auto& th = rls_.theta();
  e.electrical_identifiable = settled && rls_.Sigma(kRlsKappa) <= m_.max_kappa_sigma;
  e.position_identifiable =
      settled && rls_.Sigma(kRlsGain) <= 0.5 * m_.recursive.initial_sigma_gain;
  e.value[kKappa] = th[kRlsKappa];
  e.sigma[kKappa] = rls_.Sigma(kRlsKappa);
  e.value[kCoulomb] = model_.coulomb + th[kRlsCoulombExcess];
  e.sigma[kCoulomb] = rls_.Sigma(kRlsCoulombExcess);
  e.value[kGain] = th[kRlsGain];
  e.sigma[kGain] = rls_.Sigma(kRlsGain);
  e.value[kBias] = th[kRlsBias];
  e.sigma[kBias] = rls_.Sigma(kRlsBias);
  e.rms_torque = rms[0];
  e.rms_power = rms[1];
  e.power_weight = m_.power_weight;
  e.rms_position = rms[2];
  out_.diagnosis = detector_.Step(model_, e);
  if (m_.separation.stall_fraction > 0.0) ApplyStall(e.electrical_identifiable, &out_.diagnosis);
  out_.updated = true;
  ++out_.checks;
  out_.isolated_mode = -1;
  double best = -1.0;
  for (int mode = 0; mode < kNumModes; ++mode) {
    if (!out_.diagnosis.mode_active[mode]) continue;
    const double c = out_.diagnosis.confidence[mode];
    const double cv = std::isfinite(c) ? c : -0.5;
    if (out_.isolated_mode < 0 || cv > best) {
      out_.isolated_mode = mode;
      best = cv;
    }
  }
}

// ModeSeparator::ApplyJam's stalled-jam rule on the last window_blocks checks: `persistence`
// stall checks confirm, `persistence` identified checks without a stall clear; a stall begun
// within stall_residual_checks of a residual alarm is unknown; otherwise jam, with bearing_wear
// beside it (the group) while the episode's largest excess is within bearing_wear_max, and the
// winding, unknown (and bearing, beyond it) alarms not reported.
void OnboardMonitor::ApplyStall(bool identified, WindowDiagnosis* d) {
  int n = 0;
  double sum = 0.0;
  const bool full = blocks_ >= static_cast<std::size_t>(m_.window_blocks);
  if (full) {
    for (int j = 0; j < m_.window_blocks; ++j) {
      n += ring_stall_n_[static_cast<std::size_t>(j)];
      sum += ring_stall_sum_[static_cast<std::size_t>(j)];
    }
  }
  const double fraction =
      static_cast<double>(n) / static_cast<double>(m_.window_blocks * m_.step_bins);
  const double excess = n > 0 ? sum / n : kNaN;
  const bool stall_window = full && IsStallWindow(fraction, excess, m_.separation);
  stall_.Update(stall_window, identified, d->alarm[kIndResidual], excess,
                m_.detection.persistence, m_.stall_residual_checks);
  if (!stall_.active) return;
  d->mode_active[kModeWindingShort] = false;
  d->mode_active[kModeUnknown] = false;
  if (stall_.unknown) {
    d->mode_active[kModeBearingWear] = false;
    d->mode_active[kModeUnknown] = true;
  } else {
    d->mode_active[kModeJam] = true;
    d->mode_active[kModeBearingWear] =
        stall_.peak <= m_.separation.bearing_wear_max && d->alarm[kIndFriction];
    d->severity[kModeJam] = stall_.peak;
    d->severity_sigma[kModeJam] = 0.0;
    d->confidence[kModeJam] = 1.0;
  }
  d->mode_mask = 0;
  for (int m = 0; m < kNumModes; ++m) {
    if (d->mode_active[m]) d->mode_mask |= 1 << m;
  }
}

}  // namespace emaphm::diagnosis
