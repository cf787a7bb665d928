#include "emaphm/diagnosis/config.h"

#include <filesystem>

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

void ParseModel(const yaml::Node& n, ReducedModelParams* m) {
  n.CheckKeys({"lead", "gear_ratio", "current_limit", "temp_coefficient", "temp_ref",
               "friction_smoothing_speed", "torque_constant", "resistance_ref",
               "bus_power_offset", "coulomb", "viscous", "inertia", "efficiency_drive",
               "efficiency_back", "position_scale", "position_offset"});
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

}  // namespace

DiagnosisConfig ParseDiagnosisConfig(const yaml::Node& root, const std::string& base_dir) {
  DiagnosisConfig c;
  c.source = root.file();
  root.CheckKeys({"calibration", "model", "channel_map", "input", "window", "estimator",
                  "efficiency_tracking",
                  "recursive", "detection", "evaluation", "description"});
  if (auto n = root.Optional("calibration")) {
    const std::string p = n->As<std::string>();
    c.calibration_mark = n->mark();
    std::filesystem::path path(p);
    c.calibration_path = path.is_absolute() ? p : (std::filesystem::path(base_dir) / path).string();
  }
  if (auto n = root.Optional("model")) ParseModel(*n, &c.model);
  if (auto n = root.Optional("channel_map")) c.channel_map = *n;
  if (auto n = root.Optional("input")) {
    n->CheckKeys({"skip_nan", "current_method", "back_emf", "pole_pairs", "angle_offset"});
    ExtractOptions& x = c.options.extract;
    x.skip_nan = n->Get<bool>("skip_nan", false);
    if (auto m = n->Optional("current_method")) {
      const std::string s = m->As<std::string>();
      if (s == "angle") {
        x.current_method = CurrentMethod::kAngle;
      } else if (s == "command_sign") {
        x.current_method = CurrentMethod::kCommandSign;
      } else {
        throw m->Error("unknown current_method '" + s + "' (expected angle or command_sign)");
      }
    }
    if (auto m = n->Optional("back_emf")) {
      const std::string s = m->As<std::string>();
      if (s == "trapezoidal") {
        x.back_emf = BackEmfKind::kTrapezoidal;
      } else if (s == "sinusoidal") {
        x.back_emf = BackEmfKind::kSinusoidal;
      } else {
        throw m->Error("unknown back_emf '" + s + "' (expected trapezoidal or sinusoidal)");
      }
    }
    if (n->Has("pole_pairs")) {
      x.pole_pairs = n->Require<int>("pole_pairs");
      if (x.pole_pairs < 1) throw n->Child("pole_pairs").Error("must be >= 1");
    }
    Number(*n, "angle_offset", &x.angle_offset);
  }
  if (auto n = root.Optional("window")) {
    n->CheckKeys({"length", "step", "bin", "limit_guard"});
    WindowOptions& w = c.options.window;
    Positive(*n, "length", &w.length);
    Positive(*n, "step", &w.step);
    Positive(*n, "bin", &w.bin);
    NonNegative(*n, "limit_guard", &w.limit_guard);
    std::string err;
    if (!w.IsValid(&err)) throw n->Error(err);
  }
  if (auto n = root.Optional("estimator")) {
    n->CheckKeys({"loss", "loss_scale", "max_iterations", "estimate_viscous",
                  "estimate_resistance", "min_speed", "min_moving_fraction", "min_valid_fraction",
                  "min_position_range", "max_kappa_sigma", "min_direction_fraction",
                  "prior_resistance", "prior_viscous", "prior_inertia", "power_weight",
                  "prior_efficiency_drive", "min_sigma_efficiency_drive", "covariance_lag"});
    WindowEstimatorOptions& e = c.options.estimator;
    if (auto l = n->Optional("loss")) {
      const std::string s = l->As<std::string>();
      if (s == "huber") {
        e.loss = LossKind::kHuber;
      } else if (s == "cauchy") {
        e.loss = LossKind::kCauchy;
      } else if (s == "none") {
        e.loss = LossKind::kNone;
      } else {
        throw l->Error("unknown loss '" + s + "' (expected huber, cauchy or none)");
      }
    }
    Positive(*n, "loss_scale", &e.loss_scale);
    if (n->Has("max_iterations")) {
      e.max_iterations = n->Require<int>("max_iterations");
      if (e.max_iterations < 1) throw n->Child("max_iterations").Error("must be >= 1");
    }
    e.estimate_viscous = n->Get<bool>("estimate_viscous", e.estimate_viscous);
    e.estimate_resistance = n->Get<bool>("estimate_resistance", e.estimate_resistance);
    NonNegative(*n, "min_speed", &e.min_speed);
    Range(*n, "min_moving_fraction", 0.0, 1.0, &e.min_moving_fraction);
    Range(*n, "min_valid_fraction", 0.0, 1.0, &e.min_valid_fraction);
    NonNegative(*n, "min_position_range", &e.min_position_range);
    Positive(*n, "max_kappa_sigma", &e.max_kappa_sigma);
    Range(*n, "min_direction_fraction", 0.0, 0.5, &e.min_direction_fraction);
    NonNegative(*n, "prior_resistance", &e.prior_resistance);
    NonNegative(*n, "prior_viscous", &e.prior_viscous);
    Positive(*n, "power_weight", &e.power_weight);
    NonNegative(*n, "prior_inertia", &e.prior_inertia);
    NonNegative(*n, "prior_efficiency_drive", &e.prior_efficiency_drive);
    Positive(*n, "min_sigma_efficiency_drive", &e.min_sigma_efficiency_drive);
    if (n->Has("covariance_lag")) {
      e.covariance_lag = n->Require<int>("covariance_lag");
      if (e.covariance_lag < 0) throw n->Child("covariance_lag").Error("must be >= 0");
    }
  }
  if (auto n = root.Optional("efficiency_tracking")) {
    n->CheckKeys({"time_constant", "min_speed", "min_load_spread", "min_bins",
                  "correlation_bins", "max_kappa_deviation", "max_friction_deviation",
                  "max_relative_sigma"});
    EfficiencyTrackerOptions& t = c.options.efficiency_tracking;
    NonNegative(*n, "time_constant", &t.time_constant);
    NonNegative(*n, "min_speed", &t.min_speed);
    Positive(*n, "min_load_spread", &t.min_load_spread);
    Positive(*n, "max_kappa_deviation", &t.max_kappa_deviation);
    Positive(*n, "max_relative_sigma", &t.max_relative_sigma);
    Positive(*n, "max_friction_deviation", &t.max_friction_deviation);
    if (n->Has("min_bins")) {
      t.min_bins = n->Require<double>("min_bins");
      if (!(t.min_bins >= 3.0)) throw n->Child("min_bins").Error("must be >= 3");
    }
    if (n->Has("correlation_bins")) {
      t.correlation_bins = n->Require<int>("correlation_bins");
      if (t.correlation_bins < 0) throw n->Child("correlation_bins").Error("must be >= 0");
    }
  }
  if (auto n = root.Optional("recursive")) {
    n->CheckKeys({"enabled", "forgetting_time", "filter_time_constant", "min_speed",
                  "noise_scale"});
    c.options.run_recursive = n->Get<bool>("enabled", true);
    RecursiveEstimatorOptions& r = c.options.recursive;
    Positive(*n, "forgetting_time", &r.forgetting_time);
    Positive(*n, "filter_time_constant", &r.filter_time_constant);
    NonNegative(*n, "min_speed", &r.min_speed);
    Positive(*n, "noise_scale", &r.noise_scale);
  }
  if (auto n = root.Optional("detection")) {
    n->CheckKeys({"false_alarm_rate", "persistence", "clear_ratio", "max_margin",
                  "min_threshold"});
    DetectionOptions& d = c.options.detection;
    Positive(*n, "false_alarm_rate", &d.false_alarm_rate);
    if (n->Has("persistence")) {
      d.persistence = n->Require<int>("persistence");
      if (d.persistence < 1) throw n->Child("persistence").Error("must be >= 1");
    }
    if (n->Has("clear_ratio")) d.clear_ratio = n->RequireInRange("clear_ratio", 0.01, 1.0);
    if (n->Has("max_margin")) d.max_margin = n->RequireInRange("max_margin", 1.0, 100.0);
    if (auto m = n->Optional("min_threshold")) {
      m->CheckKeys({"winding", "friction", "bias", "gain", "residual"});
      for (int i = 0; i < kNumIndicators; ++i) NonNegative(*m, IndicatorName(i), &d.min_threshold[i]);
    }
  }
  if (auto n = root.Optional("evaluation")) {
    n->CheckKeys({"full_scale", "detect_level", "mild_fraction", "steady_tolerance",
                  "detection_horizon"});
    EvaluationOptions& e = c.evaluation;
    static const char* const kModes[3] = {"winding_short", "bearing_wear", "position_sensor"};
    if (auto f = n->Optional("full_scale")) {
      f->CheckKeys({"winding_short", "bearing_wear", "position_sensor"});
      for (int m = 0; m < 3; ++m) Positive(*f, kModes[m], &e.full_scale[m]);
    }
    if (auto f = n->Optional("detect_level")) {
      f->CheckKeys({"winding_short", "bearing_wear", "position_sensor"});
      for (int m = 0; m < 3; ++m) Positive(*f, kModes[m], &e.detect_level[m]);
    }
    if (n->Has("mild_fraction")) e.mild_fraction = n->RequireInRange("mild_fraction", 0.01, 0.99);
    Positive(*n, "steady_tolerance", &e.steady_tolerance);
    Positive(*n, "detection_horizon", &e.detection_horizon);
  }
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
