#include "emaphm/diagnosis/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::diagnosis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double MedianStep(const SampleData& d) {
  std::vector<double> dt;
  const std::size_t n = std::min<std::size_t>(d.size(), 20001);
  dt.reserve(n);
  for (std::size_t k = 1; k < n; ++k) dt.push_back(d.t[k] - d.t[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

struct Layout {
  double dt = 0.0;
  std::size_t bin_samples = 1, window_bins = 4, step_bins = 1, guard_samples = 0;
};

Layout MakeLayout(const SampleData& d, const WindowOptions& w) {
  Layout l;
  l.dt = MedianStep(d);
  l.bin_samples = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(w.bin / l.dt)));
  const double bin_s = static_cast<double>(l.bin_samples) * l.dt;
  l.window_bins = std::max<std::size_t>(4, static_cast<std::size_t>(std::llround(w.length / bin_s)));
  l.step_bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(w.step / bin_s)));
  l.guard_samples = static_cast<std::size_t>(std::ceil(w.limit_guard / l.dt - 1e-9));
  return l;
}

// Calibration residuals (autodiff). q = (k_t, R_ref, P_0, tau_c, b, J, eta_d, eta_b).
struct TorqueCalib {
  const ReducedModelParams* m;
  Bin b;
  double sigma;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    const double s = m->Scale();
    const bool driving = s * b.force * b.w > 0.0;
    const T tl = driving ? T(s * b.force) / q[6] : T(s * b.force) * q[7];
    r[0] = (q[0] * b.i_eq - q[3] * SmoothSign(b.w / m->friction_smoothing_speed) - q[4] * b.w -
            q[5] * b.dw - tl) /
           sigma;
    return true;
  }
};
struct PowerCalib {
  const ReducedModelParams* m;
  Bin b;
  double sigma;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    const double f = 1.0 + m->temp_coefficient * (b.temperature - m->temp_ref);
    r[0] = (T(b.power) - (q[1] * f * b.sum_i2 + q[0] * (b.i_eq * b.w)) - q[2]) / sigma;
    return true;
  }
};

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

bool WindowOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(length > 0.0)) return fail("window.length must be > 0");
  if (!(step > 0.0)) return fail("window.step must be > 0");
  if (!(bin > 0.0)) return fail("window.bin must be > 0");
  if (!(bin * 4.0 <= length)) return fail("window.length must hold at least 4 bins");
  if (!(limit_guard >= 0.0)) return fail("window.limit_guard must be >= 0");
  return true;
}

bool DiagnosisOptions::IsValid(std::string* error) const {
  return window.IsValid(error) && estimator.IsValid(error) &&
         efficiency_tracking.IsValid(error) && recursive.IsValid(error) && detection.IsValid(error);
}

std::vector<WindowEstimate> EstimateWindows(const SampleData& data,
                                            const ReducedModelParams& model,
                                            const ResidualScales& scales,
                                            const DiagnosisOptions& options) {
  const Layout l = MakeLayout(data, options.window);
  const std::vector<Bin> bins = MakeBins(data, 0, data.size(), l.bin_samples, l.guard_samples);
  std::vector<std::size_t> lim_prefix(data.size() + 1, 0);
  for (std::size_t k = 0; k < data.size(); ++k) lim_prefix[k + 1] = lim_prefix[k] + data.limited[k];
  const double bin_s = static_cast<double>(l.bin_samples) * l.dt;
  EfficiencyTracker tracker(model, options.efficiency_tracking);
  std::size_t tracked_bins = 0;
  ModelState latest = NominalState(model);
  std::vector<WindowEstimate> out;
  std::vector<Bin> wbins;
  for (std::size_t j0 = 0; j0 + l.window_bins <= bins.size(); j0 += l.step_bins) {
    wbins.assign(bins.begin() + static_cast<std::ptrdiff_t>(j0),
                 bins.begin() + static_cast<std::ptrdiff_t>(j0 + l.window_bins));
    const std::size_t s0 = j0 * l.bin_samples, s1 = (j0 + l.window_bins) * l.bin_samples;
    const double lf = static_cast<double>(lim_prefix[s1] - lim_prefix[s0]) /
                      static_cast<double>(s1 - s0);
    // eta_d from the tracker state at the window end (causal), its bins corrected with the
    // latest window's kappa, tau_c, b and J.
    for (; tracked_bins < j0 + l.window_bins; ++tracked_bins) {
      tracker.Add(bins[tracked_bins], bin_s, latest);
    }
    const EfficiencyEstimate eta_end = tracker.Estimate();
    WindowEstimate e = EstimateWindow(model, scales, options.estimator, wbins, lf, &eta_end);
    if (e.electrical_identifiable && std::isfinite(e.value[kKappa]) &&
        std::isfinite(e.value[kCoulomb]) && std::isfinite(e.value[kViscous]) &&
        std::isfinite(e.value[kInertia])) {
      latest.kappa = e.value[kKappa];
      latest.coulomb = e.value[kCoulomb];
      latest.viscous = e.value[kViscous];
      latest.inertia = e.value[kInertia];
    }
    e.t_start = data.t[s0];
    e.t_end = data.t[s1 - 1];
    out.push_back(e);
  }
  return out;
}

Calibration Calibrate(const std::vector<SampleData>& runs, const ReducedModelParams& initial,
                      const DiagnosisOptions& options) {
  if (runs.empty()) throw InputError("calibration needs at least one healthy run");
  Calibration cal;
  ReducedModelParams m = initial;
  std::vector<Bin> all;
  for (const SampleData& d : runs) {
    const Layout l = MakeLayout(d, options.window);
    auto b = MakeBins(d, 0, d.size(), l.bin_samples, l.guard_samples);
    all.insert(all.end(), b.begin(), b.end());
  }
  std::vector<const Bin*> valid;
  for (const Bin& b : all) {
    if (b.electrical_valid) valid.push_back(&b);
  }
  if (valid.size() < 50) {
    throw InputError(fmt::format("calibration: only {} usable bins (not current-limited) in the "
                                 "healthy runs; at least 50 are needed",
                                 valid.size()));
  }
  // Kinematics x_meas = s theta + x_0 by linear least squares over all bins.
  {
    double st = 0, sx = 0, stt = 0, stx = 0;
    const double n = static_cast<double>(all.size());
    for (const Bin& b : all) {
      st += b.theta;
      sx += b.x_meas;
      stt += b.theta * b.theta;
      stx += b.theta * b.x_meas;
    }
    const double det = n * stt - st * st;
    if (det > 1e-12 * n * stt && stt > 0.0) {
      m.position_scale = (n * stx - st * sx) / det;
      m.position_offset = (sx - m.position_scale * st) / n;
    } else {
      m.position_scale = m.Scale();
      m.position_offset = (sx - m.position_scale * st) / n;
    }
  }
  // Torque and power equations: two passes, the second with the first pass's residual RMS.
  double q[8] = {m.torque_constant, m.resistance_ref, m.bus_power_offset, m.coulomb,
                 m.viscous,         m.inertia,        m.efficiency_drive, m.efficiency_back};
  double sig_t = 0.05 * m.TorqueCapacity(), sig_p = 10.0;
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem problem;
    for (const Bin* b : valid) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TorqueCalib, 1, 8>(
                                   new TorqueCalib{&m, *b, sig_t}),
                               new ceres::HuberLoss(3.0), q);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PowerCalib, 1, 8>(
                                   new PowerCalib{&m, *b, sig_p}),
                               new ceres::HuberLoss(3.0), q);
    }
    problem.SetParameterLowerBound(q, 0, 1e-6);
    problem.SetParameterLowerBound(q, 1, 1e-6);
    for (int i = 3; i <= 5; ++i) problem.SetParameterLowerBound(q, i, 0.0);
    problem.SetParameterLowerBound(q, 6, 0.2);
    problem.SetParameterUpperBound(q, 6, 1.0);
    problem.SetParameterLowerBound(q, 7, 0.0);
    problem.SetParameterUpperBound(q, 7, 1.0);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 100;
    so.logging_type = ceres::SILENT;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    m.torque_constant = q[0];
    m.resistance_ref = q[1];
    m.bus_power_offset = q[2];
    m.coulomb = q[3];
    m.viscous = q[4];
    m.inertia = q[5];
    m.efficiency_drive = q[6];
    m.efficiency_back = q[7];
    const ModelState s = NominalState(m);
    double ss_t = 0, ss_p = 0;
    for (const Bin* b : valid) {
      ss_t += std::pow(TorqueResidual(m, s, *b), 2);
      ss_p += std::pow(PowerResidual(m, s, *b), 2);
    }
    sig_t = std::max(std::sqrt(ss_t / static_cast<double>(valid.size())), 1e-9);
    sig_p = std::max(std::sqrt(ss_p / static_cast<double>(valid.size())), 1e-9);
  }
  // Fit quality.
  {
    const ModelState s = NominalState(m);
    std::vector<double> yt, yp, yx;
    double ss_t = 0, ss_p = 0, ss_x = 0;
    for (const Bin* b : valid) {
      yt.push_back(m.torque_constant * b->i_eq);
      yp.push_back(b->power);
      ss_t += std::pow(TorqueResidual(m, s, *b), 2);
      ss_p += std::pow(PowerResidual(m, s, *b), 2);
    }
    for (const Bin& b : all) {
      yx.push_back(b.x_meas);
      ss_x += std::pow(PositionResidual(m, s, b), 2);
    }
    auto r2 = [](const std::vector<double>& y, double ss) {
      const double mu = Mean(y);
      double tot = 0.0;
      for (double v : y) tot += (v - mu) * (v - mu);
      return tot > 0.0 ? 1.0 - ss / tot : 0.0;
    };
    cal.fit.bins = static_cast<int>(valid.size());
    cal.fit.r2_torque = r2(yt, ss_t);
    cal.fit.r2_power = r2(yp, ss_p);
    cal.fit.r2_position = r2(yx, ss_x);
    cal.fit.rms_torque = std::sqrt(ss_t / static_cast<double>(valid.size()));
    cal.fit.rms_power = std::sqrt(ss_p / static_cast<double>(valid.size()));
    cal.fit.rms_position = std::sqrt(ss_x / static_cast<double>(all.size()));
  }
  // Reference of the efficiency tracker: its final identified value on each healthy run,
  // information-weighted.
  {
    double info = 0.0, sum = 0.0;
    for (const SampleData& d : runs) {
      const Layout l = MakeLayout(d, options.window);
      EfficiencyTracker tr(m, options.efficiency_tracking);
      for (const Bin& b : MakeBins(d, 0, d.size(), l.bin_samples, l.guard_samples)) {
        tr.Add(b, static_cast<double>(l.bin_samples) * l.dt, NominalState(m));
      }
      const EfficiencyEstimate e = tr.Estimate();
      if (e.identified && e.sigma > 0.0) {
        info += 1.0 / (e.sigma * e.sigma);
        sum += e.value / (e.sigma * e.sigma);
      }
    }
    m.efficiency_drive_tracked_ref = info > 0.0 ? sum / info : 0.0;
  }
  cal.model = m;
  cal.scales.torque = std::max(cal.fit.rms_torque, 1e-9);
  cal.scales.power = std::max(cal.fit.rms_power, 1e-9);
  cal.scales.position = std::max(cal.fit.rms_position, 1e-12);

  // Healthy indicator statistics over the same windows the run uses.
  std::array<std::vector<double>, kNumIndicators> vals;
  for (const SampleData& d : runs) {
    cal.healthy_seconds += d.t.back() - d.t.front();
    for (const WindowEstimate& e : EstimateWindows(d, cal.model, cal.scales, options)) {
      ++cal.healthy_windows;
      const IndicatorValues iv = ComputeIndicators(cal.model, e);
      for (int i = 0; i < kNumIndicators; ++i) {
        if (std::isfinite(iv.value[i])) vals[i].push_back(iv.value[i]);
      }
    }
  }
  for (int i = 0; i < kNumIndicators; ++i) {
    HealthyStats& h = cal.healthy[i];
    h.windows = static_cast<int>(vals[i].size());
    if (vals[i].empty()) continue;
    h.mean = Mean(vals[i]);
    const double ref = i == kIndResidual ? 0.0 : h.mean;
    double ss = 0.0, mx = 0.0;
    for (double v : vals[i]) {
      ss += (v - h.mean) * (v - h.mean);
      mx = std::max(mx, std::abs(v - ref));
    }
    h.stddev = vals[i].size() > 1 ? std::sqrt(ss / static_cast<double>(vals[i].size() - 1)) : 0.0;
    h.max_abs_deviation = mx;
  }
  cal.thresholds = SetThresholds(cal.healthy, options.detection, options.window.step);
  return cal;
}

DiagnosisResult Diagnose(const SampleData& data, const Calibration& cal,
                         const DiagnosisOptions& options) {
  DiagnosisResult res;
  res.samples = data.size();
  res.duration = data.t.back() - data.t.front();
  const Layout l = MakeLayout(data, options.window);
  res.sample_rate = 1.0 / l.dt;
  const std::vector<WindowEstimate> est = EstimateWindows(data, cal.model, cal.scales, options);
  Detector det(cal.thresholds, options.detection);
  RecursiveEstimator rls(cal.model, cal.scales, options.recursive);
  std::size_t k_rls = 0;
  std::array<int, kNumModes> open_event;
  open_event.fill(-1);
  std::array<double, kNumModes> first_exceed;
  first_exceed.fill(kNaN);
  for (const WindowEstimate& e : est) {
    WindowRecord rec;
    rec.estimate = e;
    rec.diagnosis = det.Step(cal.model, e);
    if (options.run_recursive) {
      while (k_rls < data.size() && data.t[k_rls] <= e.t_end) rls.Update(data, k_rls++);
      rec.recursive = rls.theta();
      for (int i = 0; i < kRlsNumParams; ++i) rec.recursive_sigma[i] = rls.Sigma(i);
    } else {
      rec.recursive.fill(kNaN);
      rec.recursive_sigma.fill(kNaN);
    }
    const WindowDiagnosis& wd = rec.diagnosis;
    // Episode bookkeeping per mode.
    const std::array<bool, kNumModes> exceed = {
        wd.exceed[kIndWinding], wd.exceed[kIndFriction], wd.exceed[kIndBias] || wd.exceed[kIndGain],
        wd.exceed[kIndResidual]};
    for (int m = 0; m < kNumModes; ++m) {
      if (open_event[m] < 0) {
        if (exceed[m] && !std::isfinite(first_exceed[m])) first_exceed[m] = e.t_end;
        if (!exceed[m] && !wd.mode_active[m]) first_exceed[m] = kNaN;
        if (wd.mode_active[m]) {
          DetectionEvent ev;
          ev.mode = m;
          ev.first_exceed_time = std::isfinite(first_exceed[m]) ? first_exceed[m] : e.t_end;
          ev.confirmed_time = e.t_end;
          res.events.push_back(ev);
          open_event[m] = static_cast<int>(res.events.size() - 1);
        }
      }
      if (open_event[m] >= 0) {
        DetectionEvent& ev = res.events[static_cast<std::size_t>(open_event[m])];
        if (std::isfinite(wd.severity[m])) {
          ev.max_severity = std::max(ev.max_severity, std::abs(wd.severity[m]));
          ev.last_severity = wd.severity[m];
          ev.last_severity_sigma = wd.severity_sigma[m];
        }
        if (std::isfinite(wd.confidence[m])) {
          ev.max_confidence = std::max(ev.max_confidence, wd.confidence[m]);
        }
        if (!wd.mode_active[m]) {
          ev.cleared_time = e.t_end;
          open_event[m] = -1;
          first_exceed[m] = kNaN;
        }
      }
    }
    res.windows.push_back(rec);
  }
  return res;
}

TimeSeries ResultToTimeSeries(const DiagnosisResult& r) {
  TimeSeries ts;
  const std::size_t n = r.windows.size();
  ts.time().reserve(n);
  for (const auto& w : r.windows) ts.time().push_back(w.estimate.t_end);
  auto add = [&](const std::string& name, const std::string& unit, const std::string& desc,
                 auto get) {
    std::vector<double> v;
    v.reserve(n);
    for (const auto& w : r.windows) v.push_back(get(w));
    ts.Add(name, unit, desc, std::move(v));
  };
  add("diag.window_start", "s", "window start time", [](const WindowRecord& w) {
    return w.estimate.t_start;
  });
  static const char* const kShort[kNumParams] = {"kappa",       "coulomb",     "viscous",
                                                 "resistance_ref", "sensor_gain", "sensor_bias",
                                                 "inertia", "efficiency_drive"};
  for (int p = 0; p < kNumParams; ++p) {
    add(fmt::format("diag.estimate.{}", kShort[p]), ParamUnit(p),
        fmt::format("window estimate of {}", ParamName(p)),
        [p](const WindowRecord& w) { return w.estimate.value[p]; });
    add(fmt::format("diag.estimate.{}.sigma", kShort[p]), ParamUnit(p), "one standard deviation",
        [p](const WindowRecord& w) { return w.estimate.sigma[p]; });
  }
  add("diag.prior.efficiency_drive", "1",
      "prior mean of eta_d (quadrant-tracked, or calibrated while not identified)",
      [](const WindowRecord& w) { return w.estimate.efficiency_prior; });
  add("diag.prior.efficiency_drive.sigma", "1", "prior sigma of eta_d (0 = held fixed)",
      [](const WindowRecord& w) { return w.estimate.efficiency_prior_sigma; });
  for (int i = 0; i < kNumIndicators; ++i) {
    add(fmt::format("diag.indicator.{}", IndicatorName(i)), IndicatorUnit(i), "deviation indicator",
        [i](const WindowRecord& w) { return w.diagnosis.indicators.value[i]; });
    add(fmt::format("diag.alarm.{}", IndicatorName(i)), "1", "confirmed alarm (persistence)",
        [i](const WindowRecord& w) { return w.diagnosis.alarm[i] ? 1.0 : 0.0; });
  }
  static const char* const kSevUnit[kNumModes] = {"1", "1", "m", "1"};
  for (int m = 0; m < kNumModes; ++m) {
    add(fmt::format("diag.mode.{}", ModeName(m)), "1", "mode isolated (1) or not (0)",
        [m](const WindowRecord& w) { return w.diagnosis.mode_active[m] ? 1.0 : 0.0; });
    add(fmt::format("diag.confidence.{}", ModeName(m)), "1", "confidence that the mode is present",
        [m](const WindowRecord& w) { return w.diagnosis.confidence[m]; });
    add(fmt::format("diag.severity.{}", ModeName(m)), kSevUnit[m], "severity estimate",
        [m](const WindowRecord& w) { return w.diagnosis.severity[m]; });
    add(fmt::format("diag.severity.{}.sigma", ModeName(m)), kSevUnit[m], "one standard deviation",
        [m](const WindowRecord& w) { return w.diagnosis.severity_sigma[m]; });
  }
  add("diag.modes", "1", "bit mask of isolated modes (1 winding, 2 bearing, 4 sensor, 8 unknown)",
      [](const WindowRecord& w) { return static_cast<double>(w.diagnosis.mode_mask); });
  add("diag.flags", "1",
      "bit mask: 1 current-limited, 2 low excitation, 4 position low excitation, 8 not "
      "converged, 16 insufficient data",
      [](const WindowRecord& w) { return static_cast<double>(w.estimate.flags); });
  add("diag.limited_fraction", "1", "fraction of samples current-limited (excluded)",
      [](const WindowRecord& w) { return w.estimate.limited_fraction; });
  add("diag.rms.torque", "1", "normalised residual RMS", [](const WindowRecord& w) {
    return w.estimate.rms_torque;
  });
  add("diag.rms.power", "1", "normalised residual RMS", [](const WindowRecord& w) {
    return w.estimate.rms_power;
  });
  add("diag.rms.position", "1", "normalised residual RMS", [](const WindowRecord& w) {
    return w.estimate.rms_position;
  });
  static const char* const kRls[kRlsNumParams] = {"kappa", "coulomb_excess", "sensor_gain",
                                                  "sensor_bias"};
  static const char* const kRlsUnit[kRlsNumParams] = {"1", "N*m", "1", "m"};
  for (int i = 0; i < kRlsNumParams; ++i) {
    add(fmt::format("rls.{}", kRls[i]), kRlsUnit[i], "recursive estimate at the window end",
        [i](const WindowRecord& w) { return w.recursive[i]; });
    add(fmt::format("rls.{}.sigma", kRls[i]), kRlsUnit[i], "one standard deviation",
        [i](const WindowRecord& w) { return w.recursive_sigma[i]; });
  }
  ts.metadata()["content"] = "emaphm model-based diagnosis, per-window results";
  return ts;
}

namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

nlohmann::json SummaryToJson(const DiagnosisResult& r, const Calibration& cal) {
  nlohmann::json j;
  j["samples"] = r.samples;
  j["nan_samples_skipped"] = r.nan_skipped;
  j["duration_s"] = r.duration;
  j["sample_rate_hz"] = r.sample_rate;
  j["windows"] = r.windows.size();
  int lim = 0, low = 0, plow = 0, nc = 0, insuf = 0;
  for (const auto& w : r.windows) {
    lim += (w.estimate.flags & kFlagCurrentLimited) ? 1 : 0;
    low += (w.estimate.flags & kFlagLowExcitation) ? 1 : 0;
    plow += (w.estimate.flags & kFlagPositionLowExcitation) ? 1 : 0;
    nc += (w.estimate.flags & kFlagNotConverged) ? 1 : 0;
    insuf += (w.estimate.flags & kFlagInsufficientData) ? 1 : 0;
  }
  j["flagged_windows"] = {{"current_limited", lim},
                          {"low_excitation", low},
                          {"position_low_excitation", plow},
                          {"not_converged", nc},
                          {"insufficient_data", insuf}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) {
    events.push_back({{"mode", ModeName(e.mode)},
                      {"first_exceed_time_s", e.first_exceed_time},
                      {"confirmed_time_s", e.confirmed_time},
                      {"cleared_time_s", e.cleared_time < 0 ? nlohmann::json() : Num(e.cleared_time)},
                      {"max_severity", Num(e.max_severity)},
                      {"last_severity", Num(e.last_severity)},
                      {"last_severity_sigma", Num(e.last_severity_sigma)},
                      {"max_confidence", Num(e.max_confidence)}});
  }
  j["detections"] = events;
  nlohmann::json fin;
  if (!r.windows.empty()) {
    const auto& w = r.windows.back();
    nlohmann::json modes = nlohmann::json::array();
    for (int m = 0; m < kNumModes; ++m) {
      if (w.diagnosis.mode_active[m]) modes.push_back(ModeName(m));
      fin["severity"][ModeName(m)] = {{"value", Num(w.diagnosis.severity[m])},
                                      {"sigma", Num(w.diagnosis.severity_sigma[m])},
                                      {"confidence", Num(w.diagnosis.confidence[m])}};
    }
    fin["time_s"] = w.estimate.t_end;
    fin["isolated_modes"] = modes;
  }
  j["final"] = fin;
  nlohmann::json th;
  for (int i = 0; i < kNumIndicators; ++i) {
    th[IndicatorName(i)] = {{"threshold", cal.thresholds.h[i]},
                            {"healthy_mean", cal.thresholds.mean[i]},
                            {"healthy_stddev", cal.thresholds.stddev[i]},
                            {"unit", IndicatorUnit(i)}};
  }
  j["thresholds"] = th;
  j["severity_units"] = {{"winding_short", "1 - turns fraction of the shorted phase"},
                         {"bearing_wear", "extra friction torque / torque capacity"},
                         {"position_sensor", "bias [m]"}};
  return j;
}

nlohmann::json CalibrationToJson(const Calibration& c) {
  const ReducedModelParams& m = c.model;
  nlohmann::json j;
  j["format"] = "emaphm-diagnosis-calibration";
  j["format_version"] = 1;
  j["model"] = {{"lead", m.lead},
                {"gear_ratio", m.gear_ratio},
                {"current_limit", m.current_limit},
                {"temp_coefficient", m.temp_coefficient},
                {"temp_ref", m.temp_ref},
                {"friction_smoothing_speed", m.friction_smoothing_speed},
                {"torque_constant", m.torque_constant},
                {"resistance_ref", m.resistance_ref},
                {"bus_power_offset", m.bus_power_offset},
                {"coulomb", m.coulomb},
                {"viscous", m.viscous},
                {"inertia", m.inertia},
                {"efficiency_drive", m.efficiency_drive},
                {"efficiency_back", m.efficiency_back},
                {"efficiency_drive_tracked_ref", m.efficiency_drive_tracked_ref},
                {"position_scale", m.position_scale},
                {"position_offset", m.position_offset}};
  j["residual_scales"] = {{"torque", c.scales.torque},
                          {"power", c.scales.power},
                          {"position", c.scales.position}};
  j["fit"] = {{"bins", c.fit.bins},
              {"r2_torque", c.fit.r2_torque},
              {"r2_power", c.fit.r2_power},
              {"r2_position", c.fit.r2_position},
              {"rms_torque", c.fit.rms_torque},
              {"rms_power", c.fit.rms_power},
              {"rms_position", c.fit.rms_position}};
  j["healthy_windows"] = c.healthy_windows;
  j["healthy_seconds"] = c.healthy_seconds;
  for (int i = 0; i < kNumIndicators; ++i) {
    const auto& h = c.healthy[i];
    j["indicators"][IndicatorName(i)] = {{"windows", h.windows},
                                         {"mean", h.mean},
                                         {"stddev", h.stddev},
                                         {"max_abs_deviation", h.max_abs_deviation},
                                         {"threshold", c.thresholds.h[i]},
                                         {"unit", IndicatorUnit(i)}};
  }
  j["threshold_z"] = c.thresholds.z;
  j["threshold_window_probability"] = c.thresholds.window_probability;
  return j;
}

Calibration CalibrationFromJson(const nlohmann::json& j, const std::string& source) {
  auto get = [&](const nlohmann::json& obj, const std::string& path, const char* key) {
    if (!obj.is_object() || !obj.contains(key) || !obj.at(key).is_number()) {
      throw InputError(SourceMark{source, 0, 0}, path + key,
                       "missing or non-numeric entry in the calibration file");
    }
    return obj.at(key).get<double>();
  };
  if (!j.is_object() || j.value("format", std::string()) != "emaphm-diagnosis-calibration") {
    throw InputError(SourceMark{source, 0, 0}, "format",
                     "not an emaphm diagnosis calibration file (expected format "
                     "'emaphm-diagnosis-calibration'; write one with 'emaphm diagnose calibrate')");
  }
  Calibration c;
  const auto& mj = j.contains("model") ? j.at("model") : nlohmann::json();
  ReducedModelParams& m = c.model;
  m.lead = get(mj, "model.", "lead");
  m.gear_ratio = get(mj, "model.", "gear_ratio");
  m.current_limit = get(mj, "model.", "current_limit");
  m.temp_coefficient = get(mj, "model.", "temp_coefficient");
  m.temp_ref = get(mj, "model.", "temp_ref");
  m.friction_smoothing_speed = get(mj, "model.", "friction_smoothing_speed");
  m.torque_constant = get(mj, "model.", "torque_constant");
  m.resistance_ref = get(mj, "model.", "resistance_ref");
  m.bus_power_offset = get(mj, "model.", "bus_power_offset");
  m.coulomb = get(mj, "model.", "coulomb");
  m.viscous = get(mj, "model.", "viscous");
  m.inertia = get(mj, "model.", "inertia");
  m.efficiency_drive = get(mj, "model.", "efficiency_drive");
  m.efficiency_back = get(mj, "model.", "efficiency_back");
  // Optional (calibrations before the efficiency tracker have none: 0 = tracked values as-is).
  if (mj.is_object() && mj.contains("efficiency_drive_tracked_ref")) {
    m.efficiency_drive_tracked_ref = get(mj, "model.", "efficiency_drive_tracked_ref");
  }
  m.position_scale = get(mj, "model.", "position_scale");
  m.position_offset = get(mj, "model.", "position_offset");
  std::string err;
  if (!m.IsValid(&err)) throw InputError(SourceMark{source, 0, 0}, "model", err);
  const auto& sj = j.contains("residual_scales") ? j.at("residual_scales") : nlohmann::json();
  c.scales.torque = get(sj, "residual_scales.", "torque");
  c.scales.power = get(sj, "residual_scales.", "power");
  c.scales.position = get(sj, "residual_scales.", "position");
  if (!(c.scales.torque > 0 && c.scales.power > 0 && c.scales.position > 0)) {
    throw InputError(SourceMark{source, 0, 0}, "residual_scales", "scales must be > 0");
  }
  const auto& fj = j.contains("fit") ? j.at("fit") : nlohmann::json();
  c.fit.bins = static_cast<int>(get(fj, "fit.", "bins"));
  c.fit.r2_torque = get(fj, "fit.", "r2_torque");
  c.fit.r2_power = get(fj, "fit.", "r2_power");
  c.fit.r2_position = get(fj, "fit.", "r2_position");
  c.fit.rms_torque = get(fj, "fit.", "rms_torque");
  c.fit.rms_power = get(fj, "fit.", "rms_power");
  c.fit.rms_position = get(fj, "fit.", "rms_position");
  c.healthy_windows = static_cast<int>(get(j, "", "healthy_windows"));
  c.healthy_seconds = get(j, "", "healthy_seconds");
  c.thresholds.z = get(j, "", "threshold_z");
  c.thresholds.window_probability = get(j, "", "threshold_window_probability");
  const auto& ij = j.contains("indicators") ? j.at("indicators") : nlohmann::json();
  for (int i = 0; i < kNumIndicators; ++i) {
    const std::string name = IndicatorName(i);
    if (!ij.is_object() || !ij.contains(name)) {
      throw InputError(SourceMark{source, 0, 0}, "indicators." + name, "missing indicator");
    }
    const auto& e = ij.at(name);
    const std::string path = "indicators." + name + ".";
    c.healthy[i].windows = static_cast<int>(get(e, path, "windows"));
    c.healthy[i].mean = get(e, path, "mean");
    c.healthy[i].stddev = get(e, path, "stddev");
    c.healthy[i].max_abs_deviation = get(e, path, "max_abs_deviation");
    c.thresholds.h[i] = get(e, path, "threshold");
    c.thresholds.mean[i] = i == kIndResidual ? 0.0 : c.healthy[i].mean;
    c.thresholds.stddev[i] = c.healthy[i].stddev;
  }
  return c;
}

}  // namespace emaphm::diagnosis
