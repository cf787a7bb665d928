// Reading the design model from YAML, with includes (format: docs/design-model.md). The
// `analysis:` settings are read in model_settings.cc, the writer is model_writer.cc.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model_fields.h"

namespace emaphm::design {

namespace {

using namespace detail;

Block ParseBlock(const Node& n) {
  n.CheckKeys({"id", "name", "description", "parent", "lru"});
  Block b;
  b.id = Id(n);
  b.name = n.Get<std::string>("name", b.id);
  b.description = n.Get<std::string>("description", "");
  b.parent = OptionalRef(n, "parent");
  b.lru = n.Get<bool>("lru", false);
  b.mark = n.mark();
  b.key = n.path();
  return b;
}

Connection ParseConnection(const Node& n) {
  n.CheckKeys({"from", "to", "type", "description"});
  Connection c;
  c.from = ReadRef(n.Child("from"));
  c.to = ReadRef(n.Child("to"));
  if (auto t = n.Optional("type")) {
    c.type = t->AsEnum<ConnectionType>();
  }
  c.mark = n.mark();
  c.key = n.path();
  return c;
}

SimulatorLink ParseSimulatorLink(const Node& s) {
  s.CheckKeys({"target", "kind", "severity_range"});
  SimulatorLink link;
  link.target = s.Require<std::string>("target");
  link.kind = s.Require<std::string>("kind");
  // The simulator's fault kinds (libs/sim FaultKind, which design does not depend on).
  static const std::vector<std::string> kinds = {"gain",  "bias",  "offset",
                                                 "stuck", "drift", "noise"};
  if (std::find(kinds.begin(), kinds.end(), link.kind) == kinds.end()) {
    std::string msg = fmt::format("unknown fault kind '{}' (expected one of: {})", link.kind,
                                  fmt::join(kinds, ", "));
    const std::string near = yaml::ClosestMatch(link.kind, kinds);
    if (!near.empty()) msg += fmt::format("; did you mean '{}'?", near);
    throw s.Child("kind").Error(msg);
  }
  const Node r = s.Child("severity_range");
  const std::vector<double> range = r.AsDoubleVector();
  if (range.size() != 2 || !(range[0] <= range[1])) {
    throw r.Error("severity_range must be [min, max] with min <= max");
  }
  link.severity_min = range[0];
  link.severity_max = range[1];
  link.mark = s.mark();
  link.target_mark = s.Child("target").mark();
  link.severity_mark = r.mark();
  link.key = s.path();
  return link;
}

FailureMode ParseFailureMode(const Node& n) {
  n.CheckKeys({"id", "block", "description", "severity", "rate", "weibull", "mode_ratio",
               "effect_probability", "safety_critical", "flight_critical", "causes", "symptoms",
               "simulator", "source"});
  FailureMode m;
  m.id = Id(n);
  m.block = ReadRef(n.Child("block"));
  m.description = n.Get<std::string>("description", "");
  {
    const Node s = n.Child("severity");
    m.severity = s.As<int>();
    if (m.severity < 1 || m.severity > 4) {
      throw s.Error(
          fmt::format("severity must be 1 (catastrophic) .. 4 (minor), got {}", m.severity));
    }
  }
  const bool has_rate = n.Has("rate");
  const bool has_weibull = n.Has("weibull");
  if (has_rate && has_weibull) {
    throw n.Child("weibull").Error("give either 'rate' or 'weibull', not both");
  }
  if (!has_rate && !has_weibull) {
    throw InputError(n.mark(), n.path().empty() ? "rate" : n.path() + ".rate",
                     "missing failure rate: give 'rate' (per 10^6 h) or 'weibull'");
  }
  if (has_rate) {
    m.life.rate_per_mh = n.RequirePositive("rate");
  } else {
    const Node w = n.Child("weibull");
    w.CheckKeys({"shape", "scale_h"});
    m.life.weibull = true;
    m.life.shape = w.RequirePositive("shape");
    m.life.scale_h = w.RequirePositive("scale_h");
  }
  m.mode_ratio = Probability(n, "mode_ratio", 1.0, false);
  m.effect_probability = Probability(n, "effect_probability", 1.0, true);
  m.safety_critical = n.Get<bool>("safety_critical", false);
  m.flight_critical = n.Get<bool>("flight_critical", false);
  m.causes = RefList(n, "causes");
  m.symptoms = RefList(n, "symptoms");
  if (auto s = n.Optional("simulator")) m.simulator = ParseSimulatorLink(*s);
  m.source = n.Get<std::string>("source", "");
  m.mark = n.mark();
  m.key = n.path();
  return m;
}

Event ParseEvent(const Node& n, bool effect) {
  if (effect) {
    n.CheckKeys({"id", "block", "description", "level", "leads_to"});
  } else {
    n.CheckKeys({"id", "block", "description", "leads_to"});
  }
  Event e;
  e.id = Id(n);
  e.block = OptionalRef(n, "block");
  e.description = n.Get<std::string>("description", "");
  if (effect) {
    if (auto l = n.Optional("level")) {
      e.level = l->AsEnum<EffectLevel>();
    }
  }
  e.leads_to = RefList(n, "leads_to");
  e.mark = n.mark();
  e.key = n.path();
  return e;
}

Sensor ParseSensor(const Node& n) {
  n.CheckKeys(
      {"id", "name", "block", "observes", "cost", "weight_kg", "rate", "baseline", "description"});
  Sensor s;
  s.id = Id(n);
  s.name = n.Get<std::string>("name", s.id);
  s.block = OptionalRef(n, "block");
  s.observes = RefList(n, "observes");
  s.cost = NonNegative(n, "cost", 0.0);
  s.weight_kg = NonNegative(n, "weight_kg", 0.0);
  if (n.Has("rate")) s.rate_per_mh = n.RequirePositive("rate");
  s.baseline = n.Get<bool>("baseline", false);
  s.mark = n.mark();
  s.key = n.path();
  return s;
}

Algorithm ParseAlgorithm(const Node& n) {
  n.CheckKeys({"id", "name", "type", "sensors", "detects", "detection_probability",
               "false_alarm_probability", "lead_time_h", "cost", "weight_kg", "baseline",
               "description"});
  Algorithm a;
  a.id = Id(n);
  a.name = n.Get<std::string>("name", a.id);
  a.type = n.Child("type").AsEnum<AlgorithmType>();
  a.sensors = RefList(n, "sensors");
  a.detects = RefList(n, "detects");
  a.detection_probability = Probability(n, "detection_probability", 1.0, false);
  a.false_alarm_probability = Probability(n, "false_alarm_probability", 0.0, true);
  a.lead_time_h = NonNegative(n, "lead_time_h", 0.0);
  if (a.type == AlgorithmType::kPrognostic && !(a.lead_time_h > 0)) {
    throw InputError(n.mark(), n.path() + ".lead_time_h",
                     "a prognostic algorithm needs lead_time_h > 0");
  }
  a.cost = NonNegative(n, "cost", 0.0);
  a.weight_kg = NonNegative(n, "weight_kg", 0.0);
  a.baseline = n.Get<bool>("baseline", false);
  a.mark = n.mark();
  a.key = n.path();
  return a;
}

MaintenanceTask ParseTask(const Node& n) {
  n.CheckKeys({"id", "description", "addresses", "lrus", "duration_h", "cost"});
  MaintenanceTask t;
  t.id = Id(n);
  t.description = n.Get<std::string>("description", "");
  t.addresses = RefList(n, "addresses");
  t.lrus = RefList(n, "lrus");
  t.duration_h = NonNegative(n, "duration_h", 0.0);
  t.cost = NonNegative(n, "cost", 0.0);
  t.mark = n.mark();
  t.key = n.path();
  return t;
}

template <typename T, typename F>
void ParseList(const Node& root, std::string_view key, std::vector<T>* out, Problems* problems,
               std::vector<std::string>* invalid_ids, F parse) {
  auto list = root.Optional(key);
  if (!list || list->IsNull()) return;
  if (!list->IsSequence()) {
    problems->errors.push_back(list->Error("expected a sequence (list) of entries"));
    return;
  }
  for (const Node& item : list->Items()) {
    try {
      out->push_back(parse(item));
    } catch (const InputError& e) {
      problems->errors.push_back(e);
      if (item.IsMap()) {
        if (const auto id = item.Optional("id"); id && id->IsScalar()) {
          invalid_ids->push_back(id->As<std::string>());
        }
      }
    }
  }
}

void LoadInto(const Node& root, const std::string& base_dir, Model* model, Problems* problems,
              std::vector<std::string>* stack, bool is_root);

/// Reads the files `include` names (relative to base_dir) into the model; a cycle is an error.
void LoadIncludes(const Node& root, const std::string& base_dir, Model* model, Problems* problems,
                  std::vector<std::string>* stack) {
  std::vector<Node> includes;
  try {
    if (auto inc = root.Optional("include")) {
      if (inc->IsScalar()) {
        includes.push_back(*inc);
      } else {
        includes = inc->Items();
      }
    }
  } catch (const InputError& e) {
    problems->errors.push_back(e);
  }
  namespace fs = std::filesystem;
  for (const Node& inc : includes) {
    try {
      const fs::path rel(inc.As<std::string>());
      const fs::path full = rel.is_absolute() ? rel : fs::path(base_dir) / rel;
      std::error_code ec;
      const fs::path canonical = fs::weakly_canonical(full, ec);
      const std::string canon = ec ? full.lexically_normal().string() : canonical.string();
      if (std::find(stack->begin(), stack->end(), canon) != stack->end()) {
        throw inc.Error(fmt::format("include cycle: '{}' is already being read", full.string()));
      }
      if (!fs::exists(full)) {
        throw inc.Error(fmt::format("included file '{}' not found", full.string()));
      }
      const Node child = Node::LoadFile(full.string());
      model->files.push_back(full.string());
      stack->push_back(canon);
      LoadInto(child, full.parent_path().string(), model, problems, stack, false);
      stack->pop_back();
    } catch (const InputError& e) {
      problems->errors.push_back(e);
    }
  }
}

/// The `model:` header and, in the root file, the `analysis:` settings.
void LoadHeader(const Node& root, Model* model, bool is_root) {
  if (auto m = root.Optional("model")) {
    m->CheckKeys({"name", "description"});
    if (is_root) {
      model->name = m->Get<std::string>("name", "");
      model->description = m->Get<std::string>("description", "");
    }
  }
  if (auto a = root.Optional("analysis")) {
    if (!is_root) throw a->Error("analysis settings belong in the root model file");
    ParseSettings(*a, &model->settings);
  }
}

void LoadInto(const Node& root, const std::string& base_dir, Model* model, Problems* problems,
              std::vector<std::string>* stack, bool is_root) {
  if (root.IsNull()) {
    problems->errors.push_back(root.Error("empty model file"));
    return;
  }
  try {
    root.CheckKeys({"model", "include", "analysis", "blocks", "connections", "failure_modes",
                    "symptoms", "effects", "sensors", "algorithms", "maintenance"});
  } catch (const InputError& e) {
    problems->errors.push_back(e);
    if (!root.IsMap()) return;
  }
  try {
    LoadHeader(root, model, is_root);
  } catch (const InputError& e) {
    problems->errors.push_back(e);
  }
  std::vector<std::string>* bad = &model->invalid_ids;
  ParseList(root, "blocks", &model->blocks, problems, bad, ParseBlock);
  ParseList(root, "connections", &model->connections, problems, bad, ParseConnection);
  ParseList(root, "failure_modes", &model->failure_modes, problems, bad, ParseFailureMode);
  ParseList(root, "symptoms", &model->symptoms, problems, bad,
            [](const Node& n) { return ParseEvent(n, false); });
  ParseList(root, "effects", &model->effects, problems, bad,
            [](const Node& n) { return ParseEvent(n, true); });
  ParseList(root, "sensors", &model->sensors, problems, bad, ParseSensor);
  ParseList(root, "algorithms", &model->algorithms, problems, bad, ParseAlgorithm);
  ParseList(root, "maintenance", &model->maintenance, problems, bad, ParseTask);
  LoadIncludes(root, base_dir, model, problems, stack);
}

}  // namespace

Model LoadModelString(const std::string& text, const std::string& name, Problems* problems) {
  Model model;
  model.files.push_back(name);
  Node root;
  try {
    root = Node::LoadString(text, name);
  } catch (const InputError& e) {
    problems->errors.push_back(e);
    return model;
  }
  namespace fs = std::filesystem;
  const fs::path p(name);
  std::vector<std::string> stack;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(p, ec);
  stack.push_back(ec ? p.string() : canonical.string());
  const std::string base = p.has_parent_path() ? p.parent_path().string() : std::string(".");
  LoadInto(root, base, &model, problems, &stack, true);
  return model;
}

Model LoadModelFile(const std::string& path, Problems* problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problems->errors.emplace_back(SourceMark{path, 0, 0}, "", "cannot open file");
    Model model;
    model.files.push_back(path);
    return model;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadModelString(ss.str(), path, problems);
}

}  // namespace emaphm::design
