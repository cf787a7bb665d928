#include "emaphm/workflow/simulator_links.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "emaphm/diagnosis/detection.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/test_bed.h"

namespace emaphm::workflow {

namespace {

std::string WithSuggestion(std::string message, const std::string& word,
                           const std::vector<std::string>& candidates) {
  const std::string near = yaml::ClosestMatch(word, candidates);
  if (!near.empty()) message += fmt::format("; did you mean '{}'?", near);
  return message;
}

std::string KindNames(bool parameter) {
  std::vector<std::string> names;
  for (const auto& e : EnumNames(sim::FaultKind{})) {
    if (parameter ? sim::IsParameterKind(e.value) : sim::IsSignalKind(e.value)) {
      names.emplace_back(e.name);
    }
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

std::vector<std::string> SimulatorTargetNames() {
  std::vector<std::string> out;
  for (const auto& s : ema::TestBed::Signals(ema::BedConfiguration::kTestBed)) out.push_back(s.name);
  const auto& table = ema::BedParameterTable();
  for (int i = 0; i < table.size(); ++i) out.push_back(table.info(i).name);
  return out;
}

sim::FaultKind CheckSimulatorLink(const design::SimulatorLink& link) {
  const std::string key = link.key + ".target";
  const auto kind = ParseEnumName<sim::FaultKind>(link.kind);
  if (!kind) {
    throw InputError(link.mark, link.key + ".kind", fmt::format("unknown fault kind '{}'", link.kind));
  }
  const auto& table = ema::BedParameterTable();
  const int p = table.Find(link.target);
  const bool signal = ema::TestBed::FindSignal(link.target) >= 0;
  if (p < 0 && !signal) {
    throw InputError(link.target_mark, key,
                     WithSuggestion(fmt::format("unknown simulator target '{}' (see `emaphm "
                                                "targets`)",
                                                link.target),
                                    link.target, SimulatorTargetNames()));
  }
  const bool parameter = p >= 0;
  if (parameter ? !sim::IsParameterKind(*kind) : !sim::IsSignalKind(*kind)) {
    throw InputError(link.mark, link.key + ".kind",
                     fmt::format("fault kind '{}' does not apply to {} '{}' (expected one of: {})",
                                 link.kind, parameter ? "parameter" : "signal", link.target,
                                 KindNames(parameter)));
  }
  const std::string range_key = link.key + ".severity_range";
  if (parameter) {
    const sim::ParameterInfo& info = table.info(p);
    for (const double s : {link.severity_min, link.severity_max}) {
      const double v = *kind == sim::FaultKind::kGain ? info.default_value * s
                                                      : info.default_value + s;
      if (!info.Accepts(v)) {
        throw InputError(link.severity_mark, range_key,
                         fmt::format("severity {} takes '{}' to {} [{}], outside its valid range "
                                     "{} (nominal {})",
                                     s, link.target, v, info.unit, info.RangeText(),
                                     info.default_value));
      }
    }
  } else if (*kind == sim::FaultKind::kNoise && link.severity_min < 0.0) {
    throw InputError(link.severity_mark, range_key, "a noise standard deviation must be >= 0");
  }
  if (!std::isfinite(link.severity_min) || !std::isfinite(link.severity_max)) {
    throw InputError(link.severity_mark, range_key, "severity_range must be finite");
  }
  return *kind;
}

void CheckSimulatorLinks(const design::Model& model, design::Problems* problems) {
  std::vector<InputError> found;
  for (const design::FailureMode& f : model.failure_modes) {
    if (!f.simulator) continue;
    try {
      (void)CheckSimulatorLink(*f.simulator);
    } catch (const InputError& e) {
      found.push_back(e);
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const InputError& a, const InputError& b) {
    return std::tie(a.mark().file, a.mark().line, a.mark().column) <
           std::tie(b.mark().file, b.mark().line, b.mark().column);
  });
  problems->errors.insert(problems->errors.end(), found.begin(), found.end());
}

std::vector<DiagnosisOutputLink> ParseDiagnosisOutputLinks(const yaml::Node& node,
                                                           const design::Model& model) {
  std::vector<std::string> outputs;
  for (const auto& e : EnumNames(diagnosis::Mode{})) outputs.emplace_back(e.name);
  std::vector<std::string> mode_ids, algorithm_ids;
  for (const auto& f : model.failure_modes) mode_ids.push_back(f.id);
  for (const auto& a : model.algorithms) algorithm_ids.push_back(a.id);
  const auto check_id = [](const yaml::Node& n, const std::string& id,
                           const std::vector<std::string>& ids, const char* what) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
      throw n.Error(WithSuggestion(fmt::format("no {} '{}' in the design model", what, id), id, ids));
    }
  };
  std::vector<DiagnosisOutputLink> out;
  for (const auto& [name, n] : node.Entries()) {
    const auto mode = ParseEnumName<diagnosis::Mode>(name);
    if (!mode) throw n.UnknownValueError(name, outputs);
    n.CheckKeys({"failure_modes", "algorithm", "severity"});
    DiagnosisOutputLink link;
    link.output = name;
    link.mode = static_cast<int>(*mode);
    link.mark = n.mark();
    if (auto fm = n.Optional("failure_modes")) {
      for (const yaml::Node& item : fm->Items()) {
        const auto id = item.As<std::string>();
        check_id(item, id, mode_ids, "failure mode");
        for (const auto& other : out) {
          if (std::find(other.failure_modes.begin(), other.failure_modes.end(), id) !=
              other.failure_modes.end()) {
            throw item.Error(fmt::format("failure mode '{}' is already isolated by output '{}'",
                                         id, other.output));
          }
        }
        link.failure_modes.push_back(id);
      }
    }
    if (auto a = n.Optional("algorithm")) {
      link.algorithm = a->As<std::string>();
      check_id(*a, link.algorithm, algorithm_ids, "algorithm");
    }
    if (auto s = n.Optional("severity")) {
      s->CheckKeys({"scale", "offset"});
      link.severity.scale = s->Get<double>("scale", 1.0);
      link.severity.offset = s->Get<double>("offset", 0.0);
    }
    out.push_back(std::move(link));
  }
  return out;
}

const DiagnosisOutputLink* FindOutputFor(const std::vector<DiagnosisOutputLink>& links,
                                         const std::string& failure_mode) {
  for (const auto& l : links) {
    if (std::find(l.failure_modes.begin(), l.failure_modes.end(), failure_mode) !=
        l.failure_modes.end()) {
      return &l;
    }
  }
  return nullptr;
}

}  // namespace emaphm::workflow
