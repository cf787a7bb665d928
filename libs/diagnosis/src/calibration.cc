// Calibrate (diagnosis.h): the nominal parameters, residual scales, efficiency-tracker reference
// and detection thresholds from healthy runs.
#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "layout.h"

namespace emaphm::diagnosis {

namespace {

// Calibration residuals (autodiff). q = (k_t, R_ref, P_0, tau_c, b, J, eta_d, eta_b).
constexpr int kCalibParams = 8;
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

// Kinematics x_meas = s theta + x_0,r by linear least squares: s common to all runs, x_0,r per
// run (the encoder counts from zero at each power-up), i.e. s from the within-run covariance of
// theta and x_meas. The stored x_0 is the mean of the runs' offsets (used only with
// position_reference: calibration).
void FitKinematics(const std::vector<std::vector<Bin>>& runs, ReducedModelParams* m) {
  // x = s theta + x_0,r - c F: least squares of the within-run deviations on (theta, F).
  double stt = 0, stf = 0, sff = 0, stx = 0, sfx = 0, n_all = 0;
  std::vector<double> mean_t, mean_x, mean_f;
  for (const std::vector<Bin>& r : runs) {
    double st = 0, sx = 0, sf = 0;
    for (const Bin& b : r) {
      st += b.theta;
      sx += b.x_meas;
      sf += b.force;
    }
    const double n = std::max<double>(static_cast<double>(r.size()), 1.0);
    mean_t.push_back(st / n);
    mean_x.push_back(sx / n);
    mean_f.push_back(sf / n);
    for (const Bin& b : r) {
      const double dt = b.theta - mean_t.back(), df = b.force - mean_f.back();
      const double dx = b.x_meas - mean_x.back();
      stt += dt * dt;
      stf += dt * df;
      sff += df * df;
      stx += dt * dx;
      sfx += df * dx;
    }
    n_all += static_cast<double>(r.size());
  }
  const double det = stt * sff - stf * stf;
  if (stt > 1e-12 * n_all && sff > 0.0 && det > 1e-9 * stt * sff) {
    m->position_scale = (sff * stx - stf * sfx) / det;
    m->compliance = -(stt * sfx - stf * stx) / det;
  } else {
    m->position_scale = stt > 1e-12 * n_all && stt > 0.0 ? stx / stt : m->Scale();
    m->compliance = 0.0;
  }
  double x0 = 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    x0 += mean_x[r] - m->position_scale * mean_t[r] + m->compliance * mean_f[r];
  }
  m->position_offset = x0 / static_cast<double>(runs.size());
}

// Ceres' outcome of one pass, folded into the summary (the worst pass decides the status).
void RecordPass(const ceres::Solver::Summary& s, CalibrationSummary* out) {
  out->iterations += static_cast<int>(s.iterations.size());
  out->initial_cost = s.initial_cost;
  out->final_cost = s.final_cost;
  CalibrationStatus status = CalibrationStatus::kConverged;
  if (!s.IsSolutionUsable() || s.termination_type == ceres::FAILURE ||
      s.termination_type == ceres::USER_FAILURE) {
    status = CalibrationStatus::kFailure;
  } else if (s.termination_type == ceres::NO_CONVERGENCE) {
    status = CalibrationStatus::kNoConvergence;
  }
  if (static_cast<int>(status) > static_cast<int>(out->status)) {
    out->status = status;
    out->message = s.message;
  }
}

// Torque and power equations: two passes, the second with the first pass's residual RMS.
CalibrationSummary FitTorqueAndPower(const std::vector<const Bin*>& valid,
                                     const CalibrationOptions& options, ReducedModelParams* mp) {
  ReducedModelParams& m = *mp;
  CalibrationSummary summary;
  summary.status = CalibrationStatus::kConverged;
  double q[kCalibParams] = {m.torque_constant,  m.resistance_ref, m.bus_power_offset,
                            m.coulomb,          m.viscous,        m.inertia,
                            m.efficiency_drive, m.efficiency_back};
  double sig_t = 0.05 * m.TorqueCapacity(), sig_p = 10.0;
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem problem;
    for (const Bin* b : valid) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TorqueCalib, 1, kCalibParams>(
                                   new TorqueCalib{&m, *b, sig_t}),
                               new ceres::HuberLoss(options.loss_scale), q);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PowerCalib, 1, kCalibParams>(
                                   new PowerCalib{&m, *b, sig_p}),
                               new ceres::HuberLoss(options.loss_scale), q);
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
    so.max_num_iterations = options.max_iterations;
    so.logging_type = ceres::SILENT;
    so.num_threads = 1;
    ceres::Solver::Summary s;
    ceres::Solve(so, &problem, &s);
    RecordPass(s, &summary);
    if (summary.status == CalibrationStatus::kFailure) return summary;
    m.torque_constant = q[0];
    m.resistance_ref = q[1];
    m.bus_power_offset = q[2];
    m.coulomb = q[3];
    m.viscous = q[4];
    m.inertia = q[5];
    m.efficiency_drive = q[6];
    m.efficiency_back = q[7];
    const ModelState st = NominalState(m);
    double ss_t = 0, ss_p = 0;
    for (const Bin* b : valid) {
      ss_t += std::pow(TorqueResidual(m, st, *b), 2);
      ss_p += std::pow(PowerResidual(m, st, *b), 2);
    }
    sig_t = std::max(std::sqrt(ss_t / static_cast<double>(valid.size())), 1e-9);
    sig_p = std::max(std::sqrt(ss_p / static_cast<double>(valid.size())), 1e-9);
  }
  return summary;
}

FitQuality Quality(const ReducedModelParams& m, const std::vector<std::vector<Bin>>& run_bins,
                   const std::vector<double>& run_offsets, const std::vector<const Bin*>& valid) {
  const ModelState s = NominalState(m);
  std::vector<double> yt, yp, yx;
  double ss_t = 0, ss_p = 0, ss_x = 0;
  for (const Bin* b : valid) {
    yt.push_back(m.torque_constant * b->i_eq);
    yp.push_back(b->power);
    ss_t += std::pow(TorqueResidual(m, s, *b), 2);
    ss_p += std::pow(PowerResidual(m, s, *b), 2);
  }
  std::size_t n_x = 0;
  for (std::size_t r = 0; r < run_bins.size(); ++r) {
    ReducedModelParams mr = m;
    mr.position_offset = run_offsets[r];
    for (const Bin& b : run_bins[r]) {
      yx.push_back(b.x_meas);
      ss_x += std::pow(PositionResidual(mr, s, b), 2);
      ++n_x;
    }
  }
  auto r2 = [](const std::vector<double>& y, double ss) {
    const double mu = Mean(y);
    double tot = 0.0;
    for (double v : y) tot += (v - mu) * (v - mu);
    return tot > 0.0 ? 1.0 - ss / tot : 0.0;
  };
  FitQuality fit;
  fit.bins = static_cast<int>(valid.size());
  fit.r2_torque = r2(yt, ss_t);
  fit.r2_power = r2(yp, ss_p);
  fit.r2_position = r2(yx, ss_x);
  fit.rms_torque = std::sqrt(ss_t / static_cast<double>(valid.size()));
  fit.rms_power = std::sqrt(ss_p / static_cast<double>(valid.size()));
  fit.rms_position = std::sqrt(ss_x / static_cast<double>(n_x));
  return fit;
}

// Reference of the efficiency tracker: its final identified value on each healthy run,
// information-weighted (0 when no run identifies it).
double TrackedEfficiencyReference(const std::vector<SampleData>& runs, const ReducedModelParams& m,
                                  const DiagnosisOptions& options) {
  double info = 0.0, sum = 0.0;
  for (const SampleData& d : runs) {
    const Layout l = MakeLayout(d, options.window);
    EfficiencyTracker tr(m, options.efficiency_tracking);
    for (const Bin& b : LayoutBins(d, l, options)) {
      tr.Add(b, l.bin_seconds(), NominalState(m));
    }
    const EfficiencyEstimate e = tr.Estimate();
    if (e.identified && e.sigma > 0.0) {
      info += 1.0 / (e.sigma * e.sigma);
      sum += e.value / (e.sigma * e.sigma);
    }
  }
  return info > 0.0 ? sum / info : 0.0;
}

// Healthy indicator statistics over the same windows the run uses.
void HealthyStatistics(const std::vector<SampleData>& runs, const DiagnosisOptions& options,
                       Calibration* cal, AsymmetryAccumulator* asym) {
  std::array<std::vector<double>, kNumIndicators> vals, sig;
  for (const SampleData& d : runs) {
    cal->healthy_seconds += d.t.back() - d.t.front();
    const ReducedModelParams m = ReferencedModel(d, cal->model, options.extract);
    for (const WindowEstimate& e : EstimateWindows(d, m, cal->scales, options)) {
      ++cal->healthy_windows;
      const IndicatorValues iv = ComputeIndicators(cal->model, e);
      for (int i = 0; i < kNumIndicators; ++i) {
        if (!std::isfinite(iv.value[i])) continue;
        vals[i].push_back(iv.value[i]);
        sig[i].push_back(iv.sigma[i]);
      }
    }
    for (const PhaseAsymmetry& a : EstimateWindowAsymmetries(d, options)) asym->Add(a);
  }
  for (int i = 0; i < kNumIndicators; ++i) {
    HealthyStats& h = cal->healthy[i];
    h.windows = static_cast<int>(vals[i].size());
    if (vals[i].empty()) continue;
    h.mean = Mean(vals[i]);
    const double ref = i == kIndResidual ? 0.0 : h.mean;
    double ss = 0.0, mx = 0.0, mz = 0.0;
    for (std::size_t k = 0; k < vals[i].size(); ++k) {
      const double v = vals[i][k];
      ss += (v - h.mean) * (v - h.mean);
      mx = std::max(mx, std::abs(v - ref));
      if (sig[i][k] > 0.0) mz = std::max(mz, std::abs(v - ref) / sig[i][k]);
    }
    h.max_abs_z = i == kIndResidual ? 0.0 : mz;
    h.stddev = vals[i].size() > 1 ? std::sqrt(ss / static_cast<double>(vals[i].size() - 1)) : 0.0;
    h.max_abs_deviation = mx;
  }
}

}  // namespace

bool CalibrationOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (max_iterations < 1) return fail("calibration max_iterations must be >= 1");
  if (!(loss_scale > 0.0)) return fail("calibration loss_scale must be > 0");
  return true;
}

std::string CalibrationSummary::BriefReport() const {
  if (converged()) {
    return fmt::format("converged after {} iterations (cost {:.6g} -> {:.6g})", iterations,
                       initial_cost, final_cost);
  }
  return fmt::format("{} after {} iterations: {}", EnumName(status), iterations, message);
}

CalibrationSummary Calibrate(const std::vector<SampleData>& runs, const ReducedModelParams& initial,
                             const DiagnosisOptions& options, Calibration* calibration) {
  EMAPHM_CHECK(calibration != nullptr, "Calibrate needs an output");
  if (runs.empty()) throw InputError("calibration needs at least one healthy run");
  Calibration cal;
  ReducedModelParams m = initial;
  std::vector<std::vector<Bin>> run_bins;
  for (const SampleData& d : runs) {
    const Layout l = MakeLayout(d, options.window);
    run_bins.push_back(LayoutBins(d, l, options));
  }
  std::vector<const Bin*> valid;
  for (const std::vector<Bin>& r : run_bins) {
    for (const Bin& b : r) {
      if (b.electrical_valid) valid.push_back(&b);
    }
  }
  if (valid.size() < 50) {
    throw InputError(
        fmt::format("calibration: only {} usable bins (not current-limited) in the "
                    "healthy runs; at least 50 are needed",
                    valid.size()));
  }
  FitKinematics(run_bins, &m);
  const CalibrationSummary summary = FitTorqueAndPower(valid, options.calibration, &m);
  if (summary.status == CalibrationStatus::kFailure) {
    calibration->model = m;
    return summary;
  }
  std::vector<double> run_offsets;
  for (const SampleData& d : runs) {
    run_offsets.push_back(ReferencedModel(d, m, options.extract).position_offset);
  }
  cal.fit = Quality(m, run_bins, run_offsets, valid);
  m.efficiency_drive_tracked_ref = TrackedEfficiencyReference(runs, m, options);
  cal.model = m;
  cal.scales.torque = std::max(cal.fit.rms_torque, 1e-9);
  cal.scales.power = std::max(cal.fit.rms_power, 1e-9);
  cal.scales.position = std::max(cal.fit.rms_position, 1e-12);
  AsymmetryAccumulator asym(options.window.length / options.window.step);
  HealthyStatistics(runs, options, &cal, &asym);
  cal.thresholds = SetThresholds(cal.healthy, options.detection, options.window.step);
  cal.asymmetry =
      SetAsymmetryThreshold(asym.Mean(), asym.windows(), options.isolation.z,
                            options.detection.max_margin, options.isolation.min_threshold);
  *calibration = cal;
  return summary;
}

}  // namespace emaphm::diagnosis
