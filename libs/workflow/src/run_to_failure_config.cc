// Reading run-to-failure scenario files (run_to_failure.h; docs/prognostics.md §10 lists keys).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"
#include "emaphm/workflow/run_to_failure.h"

namespace emaphm::workflow {

namespace {

// A file named at `n`, relative to the scenario's directory; must exist.
std::string ResolveFile(const yaml::Node& n, const std::filesystem::path& base) {
  const std::filesystem::path p(n.As<std::string>());
  const std::filesystem::path full = p.is_absolute() ? p : base / p;
  if (!std::filesystem::is_regular_file(full)) {
    throw n.Error(fmt::format("no such file '{}'", full.string()));
  }
  return full.string();
}

void ParseMissions(const yaml::Node& list, RtfScenario* s) {
  double sum = 0.0;
  for (const yaml::Node& m : list.Items()) {
    m.CheckKeys({"name", "fraction", "set"});
    RtfMission mission;
    mission.name = m.Require<std::string>("name");
    mission.fraction = m.RequireInRange("fraction", 0.0, 1.0);
    if (const auto set = m.Optional("set")) {
      for (const yaml::Node& item : set->Items()) {
        const std::string o = item.As<std::string>();
        if (o.find('=') == std::string::npos || o.front() == '=') {
          throw item.Error(fmt::format("'{}': expected key=value", o));
        }
        mission.overrides.push_back(o);
      }
    }
    sum += mission.fraction;
    s->missions.push_back(std::move(mission));
  }
  if (s->missions.empty()) throw list.Error("needs at least one mission");
  if (std::abs(sum - 1.0) > 1e-9) {
    throw list.Error(fmt::format("mission fractions sum to {}, not 1", sum));
  }
}

double OptionalPositive(const yaml::Node& n, const char* key, double fallback) {
  return n.Has(key) ? n.RequirePositive(key) : fallback;
}

void ParseEndOfLife(const yaml::Node& n, RtfEndOfLife* e) {
  n.CheckKeys({"severity", "current_limit_fraction", "tracking_tolerance", "required_lead"});
  e->severity = OptionalPositive(n, "severity", e->severity);
  if (n.Has("current_limit_fraction")) {
    e->current_limit_fraction = n.RequireInRange("current_limit_fraction", 0.0, 1.0);
  }
  e->tracking_tolerance = OptionalPositive(n, "tracking_tolerance", e->tracking_tolerance);
  e->required_lead = OptionalPositive(n, "required_lead", e->required_lead);
}

}  // namespace

RtfScenario LoadRunToFailureScenario(const std::string& path) {
  const yaml::Node root = yaml::Node::LoadFile(path);
  root.CheckKeys({"description", "duty", "missions", "health_check", "end_of_life",
                  "max_service_time", "thermal_step", "measured_usage", "expected_usage", "seed",
                  "design_algorithm"});
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  RtfScenario s;
  s.source = path;
  const yaml::Node duty = root.Child("duty");
  duty.CheckKeys({"scenario", "segment_time", "settle_time"});
  s.duty_scenario = ResolveFile(duty.Child("scenario"), base);
  s.segment_time = duty.RequirePositive("segment_time");
  if (duty.Has("settle_time")) s.settle_time = duty.RequireInRange("settle_time", 0.0, 1e6);
  ParseMissions(root.Child("missions"), &s);
  const yaml::Node check = root.Child("health_check");
  check.CheckKeys({"scenario", "diagnosis", "interval", "after_detection"});
  s.check_scenario = ResolveFile(check.Child("scenario"), base);
  s.diagnosis_config = ResolveFile(check.Child("diagnosis"), base);
  s.check_interval = check.RequirePositive("interval");
  const double ratio = s.check_interval / s.segment_time;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw check.Child("interval")
        .Error(fmt::format("must be a multiple of duty.segment_time ({} s)", s.segment_time));
  }
  if (const auto n = check.Optional("after_detection")) {
    n->CheckKeys({"severity", "interval"});
    s.detection_severity = n->RequirePositive("severity");
    s.detected_check_interval = n->RequirePositive("interval");
    const double parts = s.segment_time / s.detected_check_interval;
    if (parts < 1.0 || std::abs(parts - std::round(parts)) > 1e-9 * parts) {
      throw n->Child("interval")
          .Error(fmt::format("must divide duty.segment_time ({} s)", s.segment_time));
    }
  }
  if (const auto n = root.Optional("end_of_life")) ParseEndOfLife(*n, &s.end_of_life);
  s.max_service_time = OptionalPositive(root, "max_service_time", s.max_service_time);
  if (!std::isfinite(s.max_service_time) || s.max_service_time < s.check_interval ||
      s.max_service_time / s.segment_time > 1e6) {
    throw root.Child("max_service_time")
        .Error("must be finite, at least one check interval and at most 1e6 segments");
  }
  s.thermal_step = OptionalPositive(root, "thermal_step", s.thermal_step);
  if (s.thermal_step > s.segment_time) {
    throw root.Child("thermal_step").Error("must not exceed duty.segment_time");
  }
  s.measured_usage = root.Get<bool>("measured_usage", s.measured_usage);
  if (const auto n = root.Optional("expected_usage")) {
    const std::string v = n->As<std::string>();
    if (v != "missions" && v != "config") throw n->UnknownValueError(v, {"missions", "config"});
    s.expected_usage_from_missions = v == "missions";
  }
  s.seed = root.Get<uint64_t>("seed", s.seed);
  s.design_algorithm = root.Get<std::string>("design_algorithm", "");
  return s;
}

}  // namespace emaphm::workflow
