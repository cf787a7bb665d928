#include "emaphm/diagnosis/config.h"

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

namespace emaphm::diagnosis {

namespace {

void Positive(const yaml::Node& n, const char* key, double* v) {
  if (n.Has(key)) *v = n.RequirePositive(key);
}
void NonNegative(const yaml::Node& n, const char* key, double* v) {
  if (n.Has(key)) {
    const double x = n.Require<double>(key);
    if (!(x >= 0.0)) throw n.Child(key).Error("must be >= 0");
    *v = x;
  }
}
void Range(const yaml::Node& n, const char* key, double lo, double hi, double* v) {
  if (n.Has(key)) *v = n.RequireInRange(key, lo, hi);
}
void Number(const yaml::Node& n, const char* key, double* v) {
  if (n.Has(key)) *v = n.Require<double>(key);
}
void AtLeast(const yaml::Node& n, const char* key, int lo, int* v) {
  if (!n.Has(key)) return;
  const int x = n.Require<int>(key);
  if (x < lo) throw n.Child(key).Error(fmt::format("must be >= {}", lo));
  *v = x;
}

void ParseModel(const yaml::Node& n, ReducedModelParams* m) {
  n.CheckKeys({"lead", "gear_ratio", "current_limit", "temp_coefficient", "temp_ref",
               "friction_smoothing_speed", "torque_constant", "resistance_ref", "bus_power_offset",
               "coulomb", "viscous", "inertia", "efficiency_drive", "efficiency_back",
               "position_scale", "position_offset"});
  Positive(n, "lead", &m->lead);
  Positive(n, "gear_ratio", &m->gear_ratio);
  Positive(n, "current_limit", &m->current_limit);
  NonNegative(n, "temp_coefficient", &m->temp_coefficient);
  Positive(n, "temp_ref", &m->temp_ref);
  Positive(n, "friction_smoothing_speed", &m->friction_smoothing_speed);
  Positive(n, "torque_constant", &m->torque_constant);
  Positive(n, "resistance_ref", &m->resistance_ref);
  Number(n, "bus_power_offset", &m->bus_power_offset);
  NonNegative(n, "coulomb", &m->coulomb);
  NonNegative(n, "viscous", &m->viscous);
  NonNegative(n, "inertia", &m->inertia);
  if (n.Has("efficiency_drive")) {
    const double e = n.Require<double>("efficiency_drive");
    if (!(e > 0.0 && e <= 1.0)) throw n.Child("efficiency_drive").Error("must be in (0, 1]");
    m->efficiency_drive = e;
  }
  Range(n, "efficiency_back", 0.0, 1.0, &m->efficiency_back);
  Number(n, "position_scale", &m->position_scale);
  Number(n, "position_offset", &m->position_offset);
}

void ParseInput(const yaml::Node& n, ExtractOptions* x) {
  n.CheckKeys({"skip_nan", "current_method", "back_emf", "pole_pairs", "angle_offset",
               "position_reference", "position_reference_time"});
  x->skip_nan = n.Get<bool>("skip_nan", false);
  if (auto m = n.Optional("current_method")) x->current_method = m->AsEnum<CurrentMethod>();
  if (auto m = n.Optional("back_emf")) x->back_emf = m->AsEnum<BackEmfShape>();
  if (n.Has("pole_pairs")) {
    x->pole_pairs = n.Require<int>("pole_pairs");
    if (x->pole_pairs < 1) throw n.Child("pole_pairs").Error("must be >= 1");
  }
  Number(n, "angle_offset", &x->angle_offset);
  if (auto m = n.Optional("position_reference")) {
    x->position_reference = m->AsEnum<PositionReference>();
  }
  Positive(n, "position_reference_time", &x->position_reference_time);
}

void ParseWindow(const yaml::Node& n, WindowOptions* w) {
  n.CheckKeys({"length", "step", "bin", "limit_guard", "residual_limit_guard", "ripple_harmonics",
               "extend"});
  Positive(n, "length", &w->length);
  Positive(n, "step", &w->step);
  Positive(n, "bin", &w->bin);
  NonNegative(n, "limit_guard", &w->limit_guard);
  NonNegative(n, "residual_limit_guard", &w->residual_limit_guard);
  AtLeast(n, "ripple_harmonics", 0, &w->ripple_harmonics);
  AtLeast(n, "extend", 1, &w->extend);
  std::string err;
  if (!w->IsValid(&err)) throw n.Error(err);
}

void ParseEstimator(const yaml::Node& n, WindowEstimatorOptions* e) {
  n.CheckKeys({"loss", "loss_scale", "max_iterations", "estimate_viscous", "estimate_resistance",
               "min_speed", "min_moving_fraction", "min_valid_fraction", "min_position_range",
               "max_kappa_sigma", "min_direction_fraction", "prior_resistance", "prior_viscous",
               "prior_inertia", "power_weight", "prior_efficiency_drive",
               "min_sigma_efficiency_drive", "covariance_lag", "leverage_correction"});
  if (auto l = n.Optional("loss")) e->loss = l->AsEnum<LossKind>();
  Positive(n, "loss_scale", &e->loss_scale);
  AtLeast(n, "max_iterations", 1, &e->max_iterations);
  e->estimate_viscous = n.Get<bool>("estimate_viscous", e->estimate_viscous);
  e->estimate_resistance = n.Get<bool>("estimate_resistance", e->estimate_resistance);
  NonNegative(n, "min_speed", &e->min_speed);
  Range(n, "min_moving_fraction", 0.0, 1.0, &e->min_moving_fraction);
  Range(n, "min_valid_fraction", 0.0, 1.0, &e->min_valid_fraction);
  NonNegative(n, "min_position_range", &e->min_position_range);
  Positive(n, "max_kappa_sigma", &e->max_kappa_sigma);
  Range(n, "min_direction_fraction", 0.0, 0.5, &e->min_direction_fraction);
  NonNegative(n, "prior_resistance", &e->prior_resistance);
  NonNegative(n, "prior_viscous", &e->prior_viscous);
  Positive(n, "power_weight", &e->power_weight);
  NonNegative(n, "prior_inertia", &e->prior_inertia);
  NonNegative(n, "prior_efficiency_drive", &e->prior_efficiency_drive);
  Positive(n, "min_sigma_efficiency_drive", &e->min_sigma_efficiency_drive);
  AtLeast(n, "covariance_lag", 0, &e->covariance_lag);
  e->leverage_correction = n.Get<bool>("leverage_correction", e->leverage_correction);
}

void ParseTracking(const yaml::Node& n, EfficiencyTrackerOptions* t) {
  n.CheckKeys({"time_constant", "min_speed", "min_load_spread", "min_bins", "correlation_bins",
               "max_kappa_deviation", "max_friction_deviation", "max_relative_sigma"});
  NonNegative(n, "time_constant", &t->time_constant);
  NonNegative(n, "min_speed", &t->min_speed);
  Positive(n, "min_load_spread", &t->min_load_spread);
  Positive(n, "max_kappa_deviation", &t->max_kappa_deviation);
  Positive(n, "max_relative_sigma", &t->max_relative_sigma);
  Positive(n, "max_friction_deviation", &t->max_friction_deviation);
  if (n.Has("min_bins")) {
    t->min_bins = n.Require<double>("min_bins");
    if (!(t->min_bins >= 3.0)) throw n.Child("min_bins").Error("must be >= 3");
  }
  AtLeast(n, "correlation_bins", 0, &t->correlation_bins);
}

void ParseRecursive(const yaml::Node& n, DiagnosisOptions* o) {
  n.CheckKeys({"enabled", "forgetting_time", "filter_time_constant", "min_speed", "noise_scale"});
  o->run_recursive = n.Get<bool>("enabled", true);
  RecursiveEstimatorOptions& r = o->recursive;
  Positive(n, "forgetting_time", &r.forgetting_time);
  Positive(n, "filter_time_constant", &r.filter_time_constant);
  NonNegative(n, "min_speed", &r.min_speed);
  Positive(n, "noise_scale", &r.noise_scale);
}

void ParseDetection(const yaml::Node& n, DetectionOptions* d) {
  n.CheckKeys({"false_alarm_rate", "persistence", "clear_ratio", "max_margin", "min_threshold",
               "common_onset", "sequential", "friction_change_ratio"});
  Positive(n, "false_alarm_rate", &d->false_alarms_per_hour);
  AtLeast(n, "persistence", 1, &d->persistence);
  if (n.Has("clear_ratio")) d->clear_ratio = n.RequireInRange("clear_ratio", 0.01, 1.0);
  if (n.Has("max_margin")) d->max_margin = n.RequireInRange("max_margin", 1.0, 100.0);
  NonNegative(n, "common_onset", &d->common_onset);
  if (n.Has("friction_change_ratio")) {
    d->friction_change_ratio = n.Get<double>("friction_change_ratio", 0.0);
    if (!(d->friction_change_ratio == 0.0 || d->friction_change_ratio >= 1.0)) {
      throw n.Child("friction_change_ratio").Error("must be 0 (off) or >= 1");
    }
  }
  d->sequential = n.Get<bool>("sequential", d->sequential);
  if (auto m = n.Optional("min_threshold")) {
    m->CheckKeys({"winding", "friction", "bias", "gain", "residual"});
    for (int i = 0; i < kNumIndicators; ++i) {
      NonNegative(*m, IndicatorName(i), &d->min_threshold[i]);
    }
  }
}

void ParseIsolation(const yaml::Node& n, PhaseAsymmetryOptions* o) {
  n.CheckKeys({"phase_asymmetry", "min_current", "max_period", "covariance_lag", "min_samples",
               "min_threshold", "z", "phase_agreement", "skip_limited_periods",
               "group_undecided"});
  o->enabled = n.Get<bool>("phase_asymmetry", o->enabled);
  o->skip_limited_periods = n.Get<bool>("skip_limited_periods", o->skip_limited_periods);
  o->group_undecided = n.Get<bool>("group_undecided", o->group_undecided);
  Positive(n, "min_current", &o->min_current);
  Positive(n, "max_period", &o->max_period);
  AtLeast(n, "covariance_lag", 0, &o->covariance_lag);
  AtLeast(n, "min_samples", 10, &o->min_samples);
  Positive(n, "min_threshold", &o->min_threshold);
  Positive(n, "z", &o->z);
  if (n.Has("phase_agreement")) o->phase_agreement = n.RequireInRange("phase_agreement", 0.5, 1.0);
}

void ParseSeparation(const yaml::Node& n, SeparationOptions* o) {
  n.CheckKeys({"backlash", "jam", "min_force", "min_flank_bins", "min_play", "jam_friction",
               "bearing_wear_max", "kappa_memory", "stall_fraction", "stall_speed",
               "stall_residual_memory"});
  o->backlash = n.Get<bool>("backlash", o->backlash);
  o->jam = n.Get<bool>("jam", o->jam);
  Positive(n, "min_force", &o->min_force);
  AtLeast(n, "min_flank_bins", 3, &o->min_flank_bins);
  Positive(n, "min_play", &o->min_play);
  Positive(n, "jam_friction", &o->jam_friction);
  Positive(n, "bearing_wear_max", &o->bearing_wear_max);
  NonNegative(n, "kappa_memory", &o->kappa_memory);
  if (n.Has("stall_fraction")) o->stall_fraction = n.RequireInRange("stall_fraction", 0.0, 1.0);
  Positive(n, "stall_speed", &o->stall_speed);
  NonNegative(n, "stall_residual_memory", &o->stall_residual_memory);
}

void ParseSeverityTracking(const yaml::Node& n, SeverityTrackingOptions* o) {
  n.CheckKeys({"enabled", "rate_sigma", "gate", "reset_after"});
  o->enabled = n.Get<bool>("enabled", o->enabled);
  if (auto r = n.Optional("rate_sigma")) {
    std::vector<std::string> modes;
    for (int m = 0; m < kNumModes; ++m) modes.emplace_back(ModeName(m));
    r->CheckKeys(modes);
    for (int m = 0; m < kNumModes; ++m) NonNegative(*r, ModeName(m), &o->rate_sigma[m]);
  }
  Positive(n, "gate", &o->gate);
  AtLeast(n, "reset_after", 1, &o->reset_after);
}

void ParseEvaluation(const yaml::Node& n, EvaluationOptions* e) {
  n.CheckKeys(
      {"full_scale", "detect_level", "mild_fraction", "steady_tolerance", "detection_horizon"});
  // One entry per evaluated mode (the first three modes; "unknown" has no truth).
  const std::vector<std::string> modes = {ModeName(0), ModeName(1), ModeName(2)};
  if (auto f = n.Optional("full_scale")) {
    f->CheckKeys(modes);
    for (int m = 0; m < 3; ++m) Positive(*f, ModeName(m), &e->full_scale[m]);
  }
  if (auto f = n.Optional("detect_level")) {
    f->CheckKeys(modes);
    for (int m = 0; m < 3; ++m) Positive(*f, ModeName(m), &e->detect_level[m]);
  }
  if (n.Has("mild_fraction")) e->mild_fraction = n.RequireInRange("mild_fraction", 0.01, 0.99);
  Positive(n, "steady_tolerance", &e->steady_tolerance);
  Positive(n, "detection_horizon", &e->detection_horizon);
}

void ParseCalibrationSolver(const yaml::Node& n, CalibrationOptions* c) {
  n.CheckKeys({"max_iterations", "loss_scale"});
  AtLeast(n, "max_iterations", 1, &c->max_iterations);
  Positive(n, "loss_scale", &c->loss_scale);
}

}  // namespace

DiagnosisConfig ParseDiagnosisConfig(const yaml::Node& root, const std::string& base_dir) {
  DiagnosisConfig c;
  c.source = root.file();
  root.CheckKeys({"calibration", "model", "channel_map", "input", "window", "estimator",
                  "efficiency_tracking", "recursive", "detection", "isolation", "evaluation",
                  "calibration_solver", "description", "separation",
                  "severity_tracking"});
  if (auto n = root.Optional("calibration")) {
    const std::string p = n->As<std::string>();
    c.calibration_mark = n->mark();
    std::filesystem::path path(p);
    c.calibration_path = path.is_absolute() ? p : (std::filesystem::path(base_dir) / path).string();
  }
  if (auto n = root.Optional("model")) ParseModel(*n, &c.model);
  if (auto n = root.Optional("channel_map")) c.channel_map = *n;
  DiagnosisOptions& o = c.options;
  if (auto n = root.Optional("input")) ParseInput(*n, &o.extract);
  if (auto n = root.Optional("window")) ParseWindow(*n, &o.window);
  if (auto n = root.Optional("estimator")) ParseEstimator(*n, &o.estimator);
  if (auto n = root.Optional("efficiency_tracking")) ParseTracking(*n, &o.efficiency_tracking);
  if (auto n = root.Optional("recursive")) ParseRecursive(*n, &o);
  if (auto n = root.Optional("detection")) ParseDetection(*n, &o.detection);
  if (auto n = root.Optional("isolation")) ParseIsolation(*n, &o.isolation);
  if (auto n = root.Optional("separation")) ParseSeparation(*n, &o.separation);
  if (auto n = root.Optional("severity_tracking")) {
    ParseSeverityTracking(*n, &o.severity_tracking);
  }
  if (auto n = root.Optional("evaluation")) ParseEvaluation(*n, &c.evaluation);
  if (auto n = root.Optional("calibration_solver")) ParseCalibrationSolver(*n, &o.calibration);
  std::string err;
  if (!c.model.IsValid(&err)) throw root.Child("model").Error(err);
  return c;
}

DiagnosisConfig LoadDiagnosisConfig(const std::string& path) {
  const yaml::Node root = yaml::Node::LoadFile(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return ParseDiagnosisConfig(root, dir.empty() ? "." : dir);
}

}  // namespace emaphm::diagnosis
