#include "emaphm/workflow/campaign_spec.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "emaphm/core/json.h"
#include "emaphm/core/random.h"
#include "emaphm/design/compiled_model.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/scenario.h"

namespace emaphm::workflow {

namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Resolve(const yaml::Node& n, const std::string& base) {
  const fs::path p(n.As<std::string>());
  const std::string full = p.is_absolute() ? p.string() : (fs::path(base) / p).string();
  if (!fs::is_regular_file(full)) throw n.Error(fmt::format("no such file '{}'", full));
  return full;
}

// The model, compiled and with its simulator links checked: the first problem is thrown.
design::Model LoadModel(const std::string& path) {
  design::Problems problems;
  design::Model model = design::LoadModelFile(path, &problems);
  if (problems.ok()) (void)design::Compile(model, &problems);
  CheckSimulatorLinks(model, &problems);
  if (!problems.ok()) throw problems.errors.front();
  return model;
}

std::vector<double> Levels(const design::SimulatorLink& l, int count) {
  if (l.severity_min == l.severity_max || count == 1) {
    return {0.5 * (l.severity_min + l.severity_max)};
  }
  std::vector<double> out;
  for (int i = 0; i < count; ++i) {
    out.push_back(l.severity_min + (l.severity_max - l.severity_min) * i / (count - 1));
  }
  return out;
}

void ParseModes(const yaml::Node& root, CampaignSpec* spec) {
  const int levels = root.Has("levels") ? static_cast<int>(root.RequireInRange("levels", 1, 100))
                                        : 3;
  std::vector<std::string> ids;
  if (auto fm = root.Optional("failure_modes"); fm && !fm->IsScalar()) {
    for (const yaml::Node& item : fm->Items()) ids.push_back(item.As<std::string>());
  } else {
    if (fm && fm->As<std::string>() != "all") throw fm->Error("expected 'all' or a list of ids");
    for (const auto& f : spec->model.failure_modes) {
      if (f.simulator) ids.push_back(f.id);
    }
  }
  std::vector<std::string> linked;
  for (const auto& f : spec->model.failure_modes) {
    if (f.simulator) linked.push_back(f.id);
  }
  const auto severities = root.Optional("severities");
  if (severities) {
    for (const auto& [id, n] : severities->Entries()) {
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
        throw n.Error(fmt::format("'{}' is not a failure mode of this campaign", id));
      }
    }
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto it = std::find_if(spec->model.failure_modes.begin(), spec->model.failure_modes.end(),
                                 [&](const design::FailureMode& f) { return f.id == ids[i]; });
    if (it == spec->model.failure_modes.end() || !it->simulator) {
      const yaml::Node item = root.Child("failure_modes").Items()[i];
      std::string msg = fmt::format("'{}' is not a failure mode with a simulator link", ids[i]);
      const std::string near = yaml::ClosestMatch(ids[i], linked);
      if (!near.empty()) msg += fmt::format("; did you mean '{}'?", near);
      throw item.Error(msg);
    }
    InsertedMode m;
    m.id = it->id;
    m.link = *it->simulator;
    m.kind = *ParseEnumName<sim::FaultKind>(m.link.kind);
    m.severities = Levels(m.link, levels);
    if (severities && severities->Has(m.id)) {
      const yaml::Node s = severities->Child(m.id);
      m.severities = s.AsDoubleVector();
      if (m.severities.empty()) throw s.Error("expected at least one severity");
      design::SimulatorLink check = m.link;
      for (const double v : m.severities) {
        check.severity_min = check.severity_max = v;
        check.severity_mark = s.mark();
        (void)CheckSimulatorLink(check);
      }
    }
    spec->modes.push_back(std::move(m));
  }
}

std::string ScalarText(const yaml::Node& n) {
  if (!n.IsScalar()) throw n.Error("expected a scalar value");
  return n.As<std::string>();
}

// Loads the point's scenario once, so that a bad override is reported at the spec's position.
void CheckPoint(const EnvelopePoint& p, const yaml::Node& where) {
  try {
    (void)ema::LoadScenarioFile(p.scenario, p.overrides);
  } catch (const InputError& e) {
    throw where.Error(fmt::format("envelope point '{}': {}", p.name, e.what()));
  }
}

void ParseEnvelope(const yaml::Node& root, const std::string& base, CampaignSpec* spec) {
  const std::string scenario = Resolve(root.Child("scenario"), base);
  const auto env = root.Optional("envelope");
  if (!env) {
    spec->envelope.push_back({"nominal", scenario, {}});
    CheckPoint(spec->envelope.back(), root.Child("scenario"));
    return;
  }
  env->CheckKeys({"duty_cycles", "draws", "ranges"});
  std::vector<std::pair<std::string, std::vector<std::string>>> cycles;
  std::vector<yaml::Node> cycle_nodes;
  if (auto dc = env->Optional("duty_cycles")) {
    for (const auto& [name, n] : dc->Entries()) {
      std::vector<std::string> sets;
      if (!n.IsNull()) {
        for (const auto& [k, v] : n.Entries()) sets.push_back(k + "=" + ScalarText(v));
      }
      cycles.emplace_back(name, std::move(sets));
      cycle_nodes.push_back(n.IsNull() ? *dc : n);
    }
  }
  if (cycles.empty()) {
    cycles.emplace_back("nominal", std::vector<std::string>{});
    cycle_nodes.push_back(*env);
  }
  const auto ranges = env->Optional("ranges");
  const int draws = env->Has("draws") ? static_cast<int>(env->RequireInRange("draws", 1, 10000))
                                      : (ranges ? 1 : 0);
  if (draws > 0 && !ranges) throw env->Child("draws").Error("draws needs `ranges`");
  std::vector<std::pair<std::string, std::array<double, 2>>> rr;
  if (ranges) {
    for (const auto& [k, n] : ranges->Entries()) {
      const std::vector<double> v = n.AsDoubleVector();
      if (v.size() != 2 || !(v[0] <= v[1])) throw n.Error("expected [lo, hi] with lo <= hi");
      rr.push_back({k, {v[0], v[1]}});
    }
  }
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    const auto& [name, sets] = cycles[c];
    if (draws == 0) {
      spec->envelope.push_back({name, scenario, sets});
      CheckPoint(spec->envelope.back(), cycle_nodes[c]);
      continue;
    }
    for (int d = 0; d < draws; ++d) {
      EnvelopePoint p{fmt::format("{}.{}", name, d), scenario, sets};
      for (const auto& [k, lohi] : rr) {
        RandomStream rs(spec->seed, fmt::format("campaign.envelope.{}.{}.{}", name, d, k));
        p.overrides.push_back(fmt::format("{}={:.17g}", k, rs.Uniform(lohi[0], lohi[1])));
      }
      CheckPoint(p, ranges ? *ranges : cycle_nodes[c]);
      spec->envelope.push_back(std::move(p));
    }
  }
}

void ParseDiagnosis(const yaml::Node& root, const std::string& base, CampaignSpec* spec) {
  spec->diagnosis_path = Resolve(root.Child("diagnosis"), base);
  const diagnosis::DiagnosisConfig c = diagnosis::LoadDiagnosisConfig(spec->diagnosis_path);
  if (c.calibration_path.empty()) {
    throw root.Child("diagnosis").Error("the diagnosis config names no `calibration:` file");
  }
  spec->diagnosis.calibration =
      diagnosis::CalibrationFromJson(ReadJsonFile(c.calibration_path), c.calibration_path);
  spec->diagnosis.options = c.options;
  spec->diagnosis.evaluation = c.evaluation;
  spec->hash_inputs.push_back(c.calibration_path);
}

}  // namespace

CampaignSpec LoadCampaignSpec(const std::string& path) {
  const yaml::Node root = yaml::Node::LoadFile(path);
  root.CheckKeys({"name", "model", "diagnosis", "scenario", "failure_modes", "levels",
                  "severities", "onset", "envelope", "replicates", "dispersion", "healthy",
                  "duration", "fidelity", "seed", "time_limit", "diagnosis_outputs"});
  CampaignSpec spec;
  spec.file = path;
  spec.text = ReadText(path);
  const std::string base = fs::path(path).parent_path().string();
  spec.name = root.Get<std::string>("name", fs::path(path).stem().string());
  spec.seed = root.Get<uint64_t>("seed", 1);
  spec.model_path = Resolve(root.Child("model"), base);
  spec.model = LoadModel(spec.model_path);
  ParseDiagnosis(root, base, &spec);
  ParseModes(root, &spec);
  if (spec.modes.empty()) throw root.Error("the campaign inserts no failure mode");
  if (auto o = root.Optional("onset")) {
    o->CheckKeys({"time", "ramp"});
    spec.onset.time = o->RequireInRange("time", 0.0, 1e9);
    if (o->Has("ramp")) spec.onset.ramp = o->RequireInRange("ramp", 0.0, 1e9);
  }
  if (root.Has("replicates")) {
    spec.replicates = static_cast<int>(root.RequireInRange("replicates", 1, 1e6));
  }
  if (auto h = root.Optional("healthy")) {
    h->CheckKeys({"runs"});
    spec.healthy_runs = static_cast<int>(h->RequireInRange("runs", 0, 1e6));
  }
  if (root.Has("duration")) spec.duration = root.RequirePositive("duration");
  if (!(spec.onset.time + spec.onset.ramp < spec.duration)) {
    throw root.Child("onset").Error("the fault onset must come before the end of the run");
  }
  if (auto f = root.Optional("fidelity")) spec.fidelity = EnumName(f->AsEnum<ema::Fidelity>());
  if (root.Has("time_limit")) spec.time_limit = root.RequirePositive("time_limit");
  if (auto d = root.Optional("dispersion")) {
    for (const auto& [k, n] : d->Entries()) {
      const double sigma = n.As<double>();
      try {
        const auto parsed = ParseDispersions({fmt::format("{}={:.17g}", k, sigma)});
        spec.dispersions.push_back(parsed.front());
      } catch (const InputError& e) {
        throw n.Error(e.what());
      }
    }
  }
  ParseEnvelope(root, base, &spec);
  for (EnvelopePoint& p : spec.envelope) {
    p.overrides.insert(p.overrides.begin(),
                       {fmt::format("duration={:.17g}", spec.duration), "fidelity=" + spec.fidelity});
  }
  spec.outputs = ParseDiagnosisOutputLinks(root.Child("diagnosis_outputs"), spec.model);
  // The hash covers the spec and every file it reads, so a changed input is a different campaign.
  std::string all = spec.text;
  for (const std::string& f : spec.model.files) all += ReadText(f);
  all += ReadText(spec.diagnosis_path);
  for (const std::string& f : spec.hash_inputs) all += ReadText(f);
  all += ReadText(spec.envelope.front().scenario);
  spec.hash = fmt::format("{:016x}", RandomStream::HashName(all));
  return spec;
}

std::vector<PlannedRun> PlanCampaign(const CampaignSpec& spec) {
  const auto& table = ema::BedParameterTable();
  std::vector<PlannedRun> out;
  const auto add = [&](PlannedRun r, const ema::BedParams& nominal) {
    r.id = static_cast<int64_t>(out.size());
    r.seed = RandomStream(spec.seed, "campaign.run." + r.name).NextU64();
    for (const Dispersion& d : spec.dispersions) {
      RandomStream rs(r.seed, "dispersion." + d.key);
      const double v =
          table.Get(nominal, table.Find(d.key)) * (1.0 + d.relative_sigma * rs.Normal());
      r.parameters.emplace_back(d.key, v);
    }
    out.push_back(std::move(r));
  };
  for (int e = 0; e < static_cast<int>(spec.envelope.size()); ++e) {
    const EnvelopePoint& p = spec.envelope[static_cast<std::size_t>(e)];
    const ema::BedParams nominal = ema::LoadScenarioFile(p.scenario, p.overrides).params;
    for (const InsertedMode& m : spec.modes) {
      for (int l = 0; l < static_cast<int>(m.severities.size()); ++l) {
        for (int r = 0; r < spec.replicates; ++r) {
          PlannedRun run;
          run.name = fmt::format("{}/L{}/{}/R{}", m.id, l, p.name, r);
          run.failure_mode = m.id;
          run.level = l;
          run.severity = m.severities[static_cast<std::size_t>(l)];
          run.envelope = e;
          run.replicate = r;
          add(std::move(run), nominal);
        }
      }
    }
    for (int r = 0; r < spec.healthy_runs; ++r) {
      PlannedRun run;
      run.name = fmt::format("healthy/{}/R{}", p.name, r);
      run.envelope = e;
      run.replicate = r;
      add(std::move(run), nominal);
    }
  }
  return out;
}

std::vector<sim::Fault> FaultsOf(const CampaignSpec& spec, const PlannedRun& run) {
  if (run.failure_mode.empty()) return {};
  const auto it = std::find_if(spec.modes.begin(), spec.modes.end(),
                               [&](const InsertedMode& m) { return m.id == run.failure_mode; });
  EMAPHM_CHECK(it != spec.modes.end(), "FaultsOf: unknown mode " + run.failure_mode);
  sim::Fault f;
  f.target = it->link.target;
  f.kind = it->kind;
  f.value = run.severity;
  f.has_value = f.kind != sim::FaultKind::kStuck;  // stuck: hold the value at onset
  f.envelope.start = spec.onset.time;
  if (spec.onset.ramp > 0.0) {
    f.envelope.shape = sim::FaultEnvelope::Shape::kRamp;
    f.envelope.full = spec.onset.time + spec.onset.ramp;
  }
  return {f};
}

}  // namespace emaphm::workflow
