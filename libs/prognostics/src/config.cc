#include "emaphm/prognostics/config.h"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "emaphm/degradation/parameter_table.h"

namespace emaphm::prognostics {

namespace dg = emaphm::degradation;

namespace {

void Number(const yaml::Node& n, const char* key, double* v) {
  if (n.Has(key)) *v = n.Require<double>(key);
}
void Positive(const yaml::Node& n, const char* key, double* v) {
  if (n.Has(key)) *v = n.RequirePositive(key);
}
void NonNegative(const yaml::Node& n, const char* key, double* v) {
  if (!n.Has(key)) return;
  const double x = n.Require<double>(key);
  if (!(x >= 0.0) || !std::isfinite(x)) throw n.Child(key).Error("must be a finite number >= 0");
  *v = x;
}
void Range(const yaml::Node& n, const char* key, double lo, double hi, double* v) {
  if (n.Has(key)) *v = n.RequireInRange(key, lo, hi);
}
void Count(const yaml::Node& n, const char* key, int lo, int hi, int* v) {
  if (!n.Has(key)) return;
  const int x = n.Require<int>(key);
  if (x < lo || x > hi) throw n.Child(key).Error(fmt::format("must be in [{}, {}]", lo, hi));
  *v = x;
}
void Text(const yaml::Node& n, const char* key, std::string* v) {
  if (n.Has(key)) *v = n.Require<std::string>(key);
}

// Reads the keys of a parameter table; a value the struct rejects is reported at its key
// (IsValid messages start with the parameter's name).
template <typename Params>
void ReadLaw(const yaml::Node& n, std::span<const dg::ParameterEntry<Params>> table, Params* p) {
  std::vector<std::string> names;
  for (const auto& e : table) names.emplace_back(e.name);
  n.CheckKeys(names);
  for (const auto& e : table) Number(n, e.name, &(p->*e.member));
  std::string err;
  if (p->IsValid(&err)) return;
  for (const auto& e : table) {
    if (err.rfind(e.name, 0) == 0 && n.Has(e.name)) throw n.Child(e.name).Error(err);
  }
  throw n.Error(err);
}

dg::Usage ParseUsage(const yaml::Node& n) {
  n.CheckKeys({"mission_duration", "segments"});
  dg::Usage u;
  NonNegative(n, "mission_duration", &u.mission_duration);
  const yaml::Node segments = n.Child("segments");
  segments.ExpectSequence();
  double sum = 0.0;
  for (const yaml::Node& s : segments.Items()) {
    s.CheckKeys({"name", "fraction", "winding_temperature", "ram_force", "ram_speed"});
    dg::DutySegment d;
    Text(s, "name", &d.name);
    d.fraction = s.RequireInRange("fraction", 0.0, 1.0);
    Positive(s, "winding_temperature", &d.point.winding_temperature);
    Number(s, "ram_force", &d.point.ram_force);
    Number(s, "ram_speed", &d.point.ram_speed);
    sum += d.fraction;
    u.segments.push_back(d);
  }
  if (u.segments.empty()) throw segments.Error("needs at least one segment");
  if (std::abs(sum - 1.0) > 1e-9) {
    throw segments.Error(fmt::format("the fractions must sum to 1 (they sum to {})", sum));
  }
  return u;
}

const char* DefaultSeverityChannel(dg::Mechanism m) {
  switch (m) {
    case dg::Mechanism::kInsulation:
      return "diag.severity.winding_short";
    case dg::Mechanism::kBearingWear:
      return "diag.severity.bearing_wear";
    case dg::Mechanism::kScrewWear:
      return "";
  }
  return "";
}

void ParseFilter(const yaml::Node& n, PrognoserOptions* o) {
  n.CheckKeys({"particles", "resample_threshold", "parameter_discount", "sigma_scale", "min_sigma",
               "seed"});
  Count(n, "particles", 2, 10000000, &o->particles);
  Range(n, "resample_threshold", 0.0, 1.0, &o->resample_threshold);
  if (n.Has("parameter_discount")) {
    const double d = n.Require<double>("parameter_discount");
    if (!(d > 1.0 / 3.0 && d <= 1.0))
      throw n.Child("parameter_discount").Error("must be in (1/3, 1]");
    o->parameter_discount = d;
  }
  Positive(n, "sigma_scale", &o->sigma_scale);
  NonNegative(n, "min_sigma", &o->min_sigma);
  if (n.Has("seed")) o->seed = n.Require<uint64_t>("seed");
}

void ParsePrediction(const yaml::Node& n, PrognosticsConfig* c) {
  n.CheckKeys({"samples", "interval", "horizon", "steps", "start_time", "start_severity",
               "interval_probability"});
  Count(n, "samples", 1, 10000000, &c->prognoser.prediction_samples);
  NonNegative(n, "interval", &c->tracking.prediction_interval);
  NonNegative(n, "horizon", &c->prognoser.horizon);
  Count(n, "steps", 1, 100000, &c->prognoser.prediction_steps);
  Number(n, "start_time", &c->tracking.start_time);
  NonNegative(n, "start_severity", &c->tracking.start_severity);
  if (n.Has("interval_probability")) {
    const double p = n.Require<double>("interval_probability");
    if (!(p > 0.0 && p < 1.0)) throw n.Child("interval_probability").Error("must be in (0, 1)");
    c->interval_probability = p;
  }
}

void ParseInitial(const yaml::Node& n, PrognosticsConfig* c) {
  n.CheckKeys({"time", "severity", "severity_sigma", "consumed_life", "consumed_life_sigma"});
  Number(n, "time", &c->tracking.initial_time);
  NonNegative(n, "severity", &c->prognoser.initial.severity);
  NonNegative(n, "severity_sigma", &c->prognoser.initial.severity_sigma);
  NonNegative(n, "consumed_life", &c->prognoser.initial.consumed_life);
  NonNegative(n, "consumed_life_sigma", &c->prognoser.initial.consumed_life_sigma);
}

void ParseMetrics(const yaml::Node& n, MetricOptions* m) {
  n.CheckKeys({"alpha", "beta", "horizon_alpha", "life_start", "lambdas", "cra_weighting",
               "coverage_levels"});
  if (n.Has("alpha")) m->alpha = n.RequireInRange("alpha", 1e-9, 1.0 - 1e-9);
  if (n.Has("beta")) m->beta = n.RequireInRange("beta", 1e-9, 1.0);
  if (n.Has("horizon_alpha"))
    m->horizon_alpha = n.RequireInRange("horizon_alpha", 1e-9, 1.0 - 1e-9);
  Number(n, "life_start", &m->life_start);
  if (n.Has("cra_weighting")) m->cra_weighting = n.Child("cra_weighting").AsEnum<CraWeighting>();
  for (const char* key : {"lambdas", "coverage_levels"}) {
    if (!n.Has(key)) continue;
    const yaml::Node list = n.Child(key);
    std::vector<double> v = list.AsDoubleVector();
    const bool lambdas = std::string(key) == "lambdas";
    for (double x : v) {
      if (lambdas ? !(x >= 0.0 && x <= 1.0) : !(x > 0.0 && x < 1.0)) {
        throw list.Error(fmt::format("{} is outside {}", x, lambdas ? "[0, 1]" : "(0, 1)"));
      }
    }
    if (v.empty()) throw list.Error("needs at least one value");
    (lambdas ? m->lambdas : m->coverage_levels) = std::move(v);
  }
}

void ParseEvaluation(const yaml::Node& n, PrognosticsConfig* c) {
  n.CheckKeys(
      {"measurement_interval", "measurement_sigma", "max_duration", "measured_usage", "usage"});
  SyntheticOptions& s = c->synthetic;
  Positive(n, "measurement_interval", &s.measurement_interval);
  s.measurement_sigma = n.RequirePositive("measurement_sigma");
  Positive(n, "max_duration", &s.max_duration);
  if (n.Has("measured_usage")) s.measured_usage = n.Require<bool>("measured_usage");
  if (n.Has("usage")) c->evaluation_usage = ParseUsage(n.Child("usage"));
  std::string err;
  if (!s.IsValid(&err)) throw n.Error(err);
  c->has_evaluation = true;
}

}  // namespace

PrognosticsConfig ParsePrognosticsConfig(const yaml::Node& root) {
  root.CheckKeys({"description", "mechanism", "law", "end_of_life_severity", "usage", "initial",
                  "filter", "prediction", "data", "metrics", "evaluation"});
  PrognosticsConfig c;
  c.source = root.file();
  c.progression = dg::DefaultProgression(root.Child("mechanism").AsEnum<dg::Mechanism>());
  if (const auto law = root.Optional("law")) {
    if (c.progression.mechanism == dg::Mechanism::kInsulation) {
      ReadLaw(*law, dg::InsulationParameterTable(), &c.progression.insulation);
    } else {
      ReadLaw(*law, dg::WearParameterTable(), &c.progression.wear);
    }
  }
  c.prognoser.end_of_life_severity = root.RequirePositive("end_of_life_severity");
  if (c.progression.mechanism == dg::Mechanism::kInsulation &&
      c.prognoser.end_of_life_severity > 1.0) {
    throw root.Child("end_of_life_severity").Error("a shorted fraction must be <= 1");
  }
  c.usage = ParseUsage(root.Child("usage"));
  c.evaluation_usage = c.usage;
  c.tracking.initial_time = 0.0;
  if (const auto n = root.Optional("initial")) ParseInitial(*n, &c);
  if (!std::isfinite(c.tracking.initial_time)) {
    throw root.Child("initial").Child("time").Error("must be finite");
  }
  c.metrics.life_start = c.tracking.initial_time;
  if (const auto n = root.Optional("filter")) ParseFilter(*n, &c.prognoser);
  if (const auto n = root.Optional("prediction")) ParsePrediction(*n, &c);
  c.channels.severity = DefaultSeverityChannel(c.progression.mechanism);
  if (const auto n = root.Optional("data")) {
    n->CheckKeys({"severity", "sigma", "winding_temperature", "ram_power"});
    Text(*n, "severity", &c.channels.severity);
    Text(*n, "sigma", &c.channels.sigma);
    Text(*n, "winding_temperature", &c.channels.winding_temperature);
    Text(*n, "ram_power", &c.channels.ram_power);
  }
  if (c.channels.sigma.empty() && !c.channels.severity.empty()) {
    c.channels.sigma = c.channels.severity + ".sigma";
  }
  if (const auto n = root.Optional("metrics")) ParseMetrics(*n, &c.metrics);
  if (const auto n = root.Optional("evaluation")) ParseEvaluation(*n, &c);
  std::string err;
  if (!c.prognoser.IsValid(&err)) throw root.Error(err);
  return c;
}

PrognosticsConfig LoadPrognosticsConfig(const std::string& path) {
  return ParsePrognosticsConfig(yaml::Node::LoadFile(path));
}

PrognoserModel MakePrognoserModel(const PrognosticsConfig& config) {
  return MakePrognoserModel(config.progression, config.usage, config.prognoser);
}

}  // namespace emaphm::prognostics
