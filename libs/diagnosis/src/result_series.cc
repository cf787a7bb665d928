// ResultToTimeSeries (diagnosis.h): the per-window results as named channels.
#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {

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
  add("diag.window_start", "s", "window start time",
      [](const WindowRecord& w) { return w.estimate.t_start; });
  for (int p = 0; p < kNumParams; ++p) {
    add(ParamName(p), ParamUnit(p), fmt::format("window estimate of the {}", ParamDescription(p)),
        [p](const WindowRecord& w) { return w.estimate.value[p]; });
    add(fmt::format("{}.sigma", ParamName(p)), ParamUnit(p), "one standard deviation",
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
  static const char* const kSevUnit[kNumModes] = {"1", "1", "m", "1", "1", "m", "1"};
  for (int m = 0; m < kNumModes; ++m) {
    add(fmt::format("diag.mode.{}", ModeName(m)), "1", "mode isolated (1) or not (0)",
        [m](const WindowRecord& w) { return w.diagnosis.mode_active[m] ? 1.0 : 0.0; });
    add(fmt::format("diag.confidence.{}", ModeName(m)), "1", "confidence that the mode is present",
        [m](const WindowRecord& w) { return w.diagnosis.confidence[m]; });
    add(fmt::format("diag.severity.{}", ModeName(m)), kSevUnit[m], "severity estimate",
        [m](const WindowRecord& w) { return w.diagnosis.severity[m]; });
    add(fmt::format("diag.severity.{}.sigma", ModeName(m)), kSevUnit[m], "one standard deviation",
        [m](const WindowRecord& w) { return w.diagnosis.severity_sigma[m]; });
    add(fmt::format("diag.severity_tracked.{}", ModeName(m)), kSevUnit[m],
        "severity given every window so far (severity_tracking)",
        [m](const WindowRecord& w) { return w.diagnosis.severity_tracked[m]; });
    add(fmt::format("diag.severity_tracked.{}.sigma", ModeName(m)), kSevUnit[m],
        "one standard deviation",
        [m](const WindowRecord& w) { return w.diagnosis.severity_tracked_sigma[m]; });
  }
  add("diag.severity_resolved", "1",
      "bit mask of the modes whose severity this window resolves (bits as diag.modes)",
      [](const WindowRecord& w) {
        int mask = 0;
        for (int m = 0; m < kNumModes; ++m) mask |= w.diagnosis.severity_resolved[m] ? 1 << m : 0;
        return static_cast<double>(mask);
      });
  add("diag.shorted_phase", "1",
      "shorted phase of winding_short: 0 a, 1 b, 2 c; -1 none or not identifiable",
      [](const WindowRecord& w) { return static_cast<double>(w.diagnosis.shorted_phase); });
  add("diag.asymmetry", "1", "phase-current asymmetry a = -min_p beta_p (NaN: not computed)",
      [](const WindowRecord& w) { return w.asymmetry.statistic; });
  add("diag.asymmetry.sigma", "1", "one standard deviation",
      [](const WindowRecord& w) { return w.asymmetry.statistic_sigma; });
  add("diag.play", "m", "drivetrain play from the flank offsets (NaN: load not reversing)",
      [](const WindowRecord& w) { return w.play.play; });
  add("diag.play.sigma", "m", "one standard deviation",
      [](const WindowRecord& w) { return w.play.sigma; });
  add("diag.stall_fraction", "1",
      "fraction of the window's bins current-limited with the motor below separation.stall_speed",
      [](const WindowRecord& w) { return w.play.stall_fraction; });
  add("diag.stall_excess", "1",
      "mean share of the torque capacity the load and friction leave unexplained in those bins",
      [](const WindowRecord& w) { return w.play.stall_excess; });
  add("diag.modes", "1",
      "bit mask of isolated modes (1 winding, 2 bearing, 4 sensor, 8 unknown, 16 "
      "demagnetization, 32 backlash, 64 jam)",
      [](const WindowRecord& w) { return static_cast<double>(w.diagnosis.mode_mask); });
  add("diag.flags", "1",
      "bit mask: 1 current-limited, 2 low excitation, 4 position low excitation, 8 not "
      "converged, 16 insufficient data, 32 commutation ripple aliased (bins excluded), 64 "
      "extended window (window.extend)",
      [](const WindowRecord& w) { return static_cast<double>(w.estimate.flags); });
  add("diag.limited_fraction", "1", "fraction of samples current-limited (excluded)",
      [](const WindowRecord& w) { return w.estimate.limited_fraction; });
  add("diag.rms.torque", "1", "normalised residual RMS",
      [](const WindowRecord& w) { return w.estimate.rms_torque; });
  add("diag.rms.power", "1", "normalised residual RMS",
      [](const WindowRecord& w) { return w.estimate.rms_power; });
  add("diag.rms.position", "1", "normalised residual RMS",
      [](const WindowRecord& w) { return w.estimate.rms_position; });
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

}  // namespace emaphm::diagnosis
