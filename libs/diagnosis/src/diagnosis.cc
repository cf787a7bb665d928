#include "emaphm/diagnosis/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "layout.h"
#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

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
  if (!(residual_limit_guard >= 0.0)) return fail("window.residual_limit_guard must be >= 0");
  if (ripple_harmonics < 0) return fail("window.ripple_harmonics must be >= 0");
  if (extend < 1 || (extend & (extend - 1)) != 0)
    return fail("window.extend must be 1, 2, 4, 8, ... (a power of two)");
  return true;
}

bool DiagnosisOptions::IsValid(std::string* error) const {
  return window.IsValid(error) && estimator.IsValid(error) && efficiency_tracking.IsValid(error) &&
         recursive.IsValid(error) && detection.IsValid(error) && isolation.IsValid(error) &&
         separation.IsValid(error) && severity_tracking.IsValid(error) &&
         calibration.IsValid(error);
}

std::vector<WindowEstimate> EstimateWindows(const SampleData& data, const ReducedModelParams& model,
                                            const ResidualScales& scales,
                                            const DiagnosisOptions& options) {
  const Layout l = MakeLayout(data, options.window);
  const std::vector<Bin> bins = LayoutBins(data, l, options);
  std::vector<std::size_t> lim_prefix(data.size() + 1, 0);
  for (std::size_t k = 0; k < data.size(); ++k) lim_prefix[k + 1] = lim_prefix[k] + data.limited[k];
  const double bin_s = l.bin_seconds();
  EfficiencyTracker tracker(model, options.efficiency_tracking);
  std::size_t tracked_bins = 0;
  ModelState latest = NominalState(model);
  std::vector<WindowEstimate> out;
  std::vector<Bin> wbins;
  // The estimate of bins [b0, b1) with the driving-efficiency prior eta: its limited fraction
  // and time span from the samples the bins cover.
  const auto estimate_bins = [&](std::size_t b0, std::size_t b1, const EfficiencyEstimate& eta) {
    wbins.assign(bins.begin() + static_cast<std::ptrdiff_t>(b0),
                 bins.begin() + static_cast<std::ptrdiff_t>(b1));
    const std::size_t s0 = b0 * l.bin_samples, s1 = b1 * l.bin_samples;
    const double lf =
        static_cast<double>(lim_prefix[s1] - lim_prefix[s0]) / static_cast<double>(s1 - s0);
    WindowEstimate e = EstimateWindow(model, scales, options.estimator, wbins, lf, &eta);
    e.t_start = data.t[s0];
    e.t_end = data.t[s1 - 1];
    return e;
  };
  std::size_t last_identified_end = 0;  // bin index: end of the last identifying regular window
  for (std::size_t j0 = 0; j0 + l.window_bins <= bins.size(); j0 += l.step_bins) {
    const std::size_t j_end = j0 + l.window_bins;
    // eta_d from the tracker state at the window end (causal), its bins corrected with the
    // latest window's kappa, tau_c, b and J.
    for (; tracked_bins < j_end; ++tracked_bins) tracker.Add(bins[tracked_bins], bin_s, latest);
    const EfficiencyEstimate eta_end = tracker.Estimate();
    WindowEstimate e = estimate_bins(j0, j_end, eta_end);
    if (e.electrical_identifiable) {
      last_identified_end = j_end;
    } else {
      // Blind for (k - 1) lengths: a k-times longer window ending here, on every k-th step.
      const std::size_t step_index = j0 / l.step_bins;
      for (std::size_t k = 2; k <= static_cast<std::size_t>(options.window.extend); k *= 2) {
        const std::size_t span = k * l.window_bins;
        if (span > j_end) break;
        if (step_index % k != 0 || j_end - last_identified_end < span - l.window_bins) continue;
        WindowEstimate x = estimate_bins(j_end - span, j_end, eta_end);
        if (!x.electrical_identifiable) continue;
        x.flags |= kFlagExtended;
        e = x;
        break;
      }
    }
    if (e.electrical_identifiable && std::isfinite(e.value[kKappa]) &&
        std::isfinite(e.value[kCoulomb]) && std::isfinite(e.value[kViscous]) &&
        std::isfinite(e.value[kInertia])) {
      latest.kappa = e.value[kKappa];
      latest.coulomb = e.value[kCoulomb];
      latest.viscous = e.value[kViscous];
      latest.inertia = e.value[kInertia];
    }
    out.push_back(e);
  }
  return out;
}

std::vector<PhaseAsymmetry> EstimateWindowAsymmetries(const SampleData& data,
                                                      const DiagnosisOptions& options) {
  const Layout l = MakeLayout(data, options.window);
  const std::vector<PhaseBinStats> bins =
      PhaseAsymmetryBins(data, l.bin_samples, options.extract.pole_pairs, options.isolation);
  std::vector<PhaseAsymmetry> out;
  for (std::size_t j0 = 0; j0 + l.window_bins <= bins.size(); j0 += l.step_bins) {
    out.push_back(EstimatePhaseAsymmetry(bins.data() + j0, l.window_bins, options.isolation));
  }
  return out;
}

std::vector<FlankPlay> EstimateWindowPlays(const SampleData& data, const ReducedModelParams& model,
                                           const DiagnosisOptions& options) {
  const Layout l = MakeLayout(data, options.window);
  const std::vector<Bin> bins = MakeBins(data, 0, data.size(), l.bin_samples, l.guard_samples);
  std::vector<FlankPlay> out;
  for (std::size_t j0 = 0; j0 + l.window_bins <= bins.size(); j0 += l.step_bins) {
    FlankPlay p = EstimateFlankPlay(bins.data() + j0, l.window_bins, model, options.separation);
    if (options.separation.jam) {
      EstimateStall(bins.data() + j0, l.window_bins, model, options.separation, &p);
    }
    out.push_back(p);
  }
  return out;
}

DiagnosisResult Diagnose(const SampleData& data, const Calibration& calibration,
                         const DiagnosisOptions& options) {
  Calibration cal = calibration;
  cal.model = ReferencedModel(data, calibration.model, options.extract);
  DiagnosisResult res;
  res.samples = data.size();
  res.duration = data.t.back() - data.t.front();
  const Layout l = MakeLayout(data, options.window);
  res.sample_rate = 1.0 / l.dt;
  const std::vector<WindowEstimate> est = EstimateWindows(data, cal.model, cal.scales, options);
  Detector det(cal.thresholds, options.detection);
  // Isolation of winding alarms by the phase asymmetry: only when enabled and calibrated.
  const bool isolate = options.isolation.enabled && cal.asymmetry.h > 0.0;
  const std::vector<PhaseAsymmetry> asym =
      isolate ? EstimateWindowAsymmetries(data, options) : std::vector<PhaseAsymmetry>();
  WindingIsolator isolator(cal.asymmetry, options.detection.persistence,
                           options.window.length / options.window.step,
                           options.isolation.phase_agreement, options.isolation.group_undecided);
  const std::vector<FlankPlay> plays = options.separation.backlash || options.separation.jam
                                           ? EstimateWindowPlays(data, cal.model, options)
                                           : std::vector<FlankPlay>();
  ModeSeparator separator(cal.thresholds, options.separation, options.detection,
                          options.window.step, options.window.length / options.window.step);
  SeverityTracker severity_tracker(options.severity_tracking, options.window.step,
                                   options.window.length / options.window.step);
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
    const std::size_t w = res.windows.size();
    if (w < asym.size()) {
      rec.asymmetry = asym[w];
      isolator.Apply(asym[w], &rec.diagnosis);
    }
    if (w < plays.size()) rec.play = plays[w];
    separator.Apply(rec.play, &rec.diagnosis);
    severity_tracker.Apply(&rec.diagnosis);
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
    const std::array<bool, kNumModes> exceed = {wd.exceed[kIndWinding], wd.exceed[kIndFriction],
                                                wd.exceed[kIndBias] || wd.exceed[kIndGain],
                                                wd.exceed[kIndResidual], wd.exceed[kIndWinding],
                                                wd.play_exceed, wd.exceed[kIndFriction]};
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
        if (std::isfinite(wd.severity_tracked[m])) {
          ev.max_severity = std::max(ev.max_severity, std::abs(wd.severity_tracked[m]));
          ev.last_severity = wd.severity_tracked[m];
          ev.last_severity_sigma = wd.severity_tracked_sigma[m];
        }
        if (std::isfinite(wd.confidence[m])) {
          ev.max_confidence = std::max(ev.max_confidence, wd.confidence[m]);
        }
        if (m == kModeWindingShort && wd.mode_active[m]) ev.shorted_phase = wd.shorted_phase;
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

}  // namespace emaphm::diagnosis
