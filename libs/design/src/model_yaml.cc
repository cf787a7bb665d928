// Reading the design model from YAML (with includes) and writing it back.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "emaphm/core/yaml.h"
#include "emaphm/design/model.h"

namespace emaphm::design {

const char* ToString(ConnectionType type) {
  switch (type) {
    case ConnectionType::kMechanical:
      return "mechanical";
    case ConnectionType::kElectrical:
      return "electrical";
    case ConnectionType::kFluid:
      return "fluid";
    case ConnectionType::kSignal:
      return "signal";
    case ConnectionType::kThermal:
      return "thermal";
  }
  return "?";
}

const char* ToString(EffectLevel level) {
  switch (level) {
    case EffectLevel::kLocal:
      return "local";
    case EffectLevel::kNextHigher:
      return "next_higher";
    case EffectLevel::kEnd:
      return "end";
  }
  return "?";
}

const char* ToString(AlgorithmType type) {
  switch (type) {
    case AlgorithmType::kBit:
      return "bit";
    case AlgorithmType::kDiagnostic:
      return "diagnostic";
    case AlgorithmType::kPrognostic:
      return "prognostic";
  }
  return "?";
}

const char* ToString(RiskRegion region) {
  switch (region) {
    case RiskRegion::kLow:
      return "low";
    case RiskRegion::kMedium:
      return "medium";
    case RiskRegion::kHigh:
      return "high";
  }
  return "?";
}

namespace {

using yaml::Node;

std::string Key(const Node& n) { return n.path(); }

Ref ReadRef(const Node& n) { return Ref{n.As<std::string>(), n.mark(), n.path()}; }

std::optional<Ref> OptionalRef(const Node& map, std::string_view key) {
  auto c = map.Optional(key);
  if (!c || c->IsNull()) return std::nullopt;
  return ReadRef(*c);
}

/// A list of ids; a single scalar is accepted as a one-element list.
std::vector<Ref> RefList(const Node& map, std::string_view key) {
  std::vector<Ref> out;
  auto c = map.Optional(key);
  if (!c || c->IsNull()) return out;
  if (c->IsScalar()) {
    out.push_back(ReadRef(*c));
    return out;
  }
  for (const Node& item : c->Items()) out.push_back(ReadRef(item));
  return out;
}

double NonNegative(const Node& map, std::string_view key, double def) {
  auto c = map.Optional(key);
  if (!c) return def;
  const double v = c->As<double>();
  if (!(v >= 0) || !std::isfinite(v)) throw c->Error(fmt::format("must be >= 0, got {}", v));
  return v;
}

double Probability(const Node& map, std::string_view key, double def, bool allow_zero) {
  auto c = map.Optional(key);
  if (!c) return def;
  const double v = c->As<double>();
  if (!(v <= 1.0) || !(allow_zero ? v >= 0.0 : v > 0.0)) {
    throw c->Error(
        fmt::format("must be a probability in {}0, 1], got {}", allow_zero ? "[" : "(", v));
  }
  return v;
}

std::string Id(const Node& map) {
  const Node c = map.Child("id");
  std::string id = c.As<std::string>();
  if (id.empty()) throw c.Error("id must not be empty");
  for (char ch : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' ||
                    ch == '-' || ch == '/';
    if (!ok) throw c.Error(fmt::format("id '{}' may contain only letters, digits and _ . - /", id));
  }
  return id;
}

template <typename E>
E ParseEnum(const Node& n, const std::vector<std::pair<std::string, E>>& table) {
  const std::string s = n.As<std::string>();
  std::vector<std::string> names;
  for (const auto& [name, value] : table) {
    if (name == s) return value;
    names.push_back(name);
  }
  std::string msg =
      fmt::format("unknown value '{}' (expected one of: {})", s, fmt::join(names, ", "));
  const std::string near = yaml::ClosestMatch(s, names);
  if (!near.empty()) msg += fmt::format("; did you mean '{}'?", near);
  throw n.Error(msg);
}

Block ParseBlock(const Node& n) {
  n.CheckKeys({"id", "name", "description", "parent", "lru"});
  Block b;
  b.id = Id(n);
  b.name = n.Get<std::string>("name", b.id);
  b.description = n.Get<std::string>("description", "");
  b.parent = OptionalRef(n, "parent");
  b.lru = n.Get<bool>("lru", false);
  b.mark = n.mark();
  b.key = Key(n);
  return b;
}

Connection ParseConnection(const Node& n) {
  n.CheckKeys({"from", "to", "type", "description"});
  Connection c;
  c.from = ReadRef(n.Child("from"));
  c.to = ReadRef(n.Child("to"));
  if (auto t = n.Optional("type")) {
    c.type = ParseEnum<ConnectionType>(*t, {{"mechanical", ConnectionType::kMechanical},
                                            {"electrical", ConnectionType::kElectrical},
                                            {"fluid", ConnectionType::kFluid},
                                            {"signal", ConnectionType::kSignal},
                                            {"thermal", ConnectionType::kThermal}});
  }
  c.mark = n.mark();
  c.key = Key(n);
  return c;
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
  if (auto s = n.Optional("simulator")) {
    s->CheckKeys({"target", "kind", "severity_range"});
    SimulatorLink link;
    link.target = s->Require<std::string>("target");
    link.kind = s->Require<std::string>("kind");
    // The simulator's fault kinds (libs/sim FaultKind).
    static const std::vector<std::string> kinds = {"gain",  "bias",  "offset",
                                                   "stuck", "drift", "noise"};
    if (std::find(kinds.begin(), kinds.end(), link.kind) == kinds.end()) {
      std::string msg = fmt::format("unknown fault kind '{}' (expected one of: {})", link.kind,
                                    fmt::join(kinds, ", "));
      const std::string near = yaml::ClosestMatch(link.kind, kinds);
      if (!near.empty()) msg += fmt::format("; did you mean '{}'?", near);
      throw s->Child("kind").Error(msg);
    }
    const Node r = s->Child("severity_range");
    const std::vector<double> range = r.AsDoubleVector();
    if (range.size() != 2 || !(range[0] <= range[1])) {
      throw r.Error("severity_range must be [min, max] with min <= max");
    }
    link.severity_min = range[0];
    link.severity_max = range[1];
    m.simulator = link;
  }
  m.source = n.Get<std::string>("source", "");
  m.mark = n.mark();
  m.key = Key(n);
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
      e.level = ParseEnum<EffectLevel>(*l, {{"local", EffectLevel::kLocal},
                                            {"next_higher", EffectLevel::kNextHigher},
                                            {"end", EffectLevel::kEnd}});
    }
  }
  e.leads_to = RefList(n, "leads_to");
  e.mark = n.mark();
  e.key = Key(n);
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
  s.key = Key(n);
  return s;
}

Algorithm ParseAlgorithm(const Node& n) {
  n.CheckKeys({"id", "name", "type", "sensors", "detects", "detection_probability",
               "false_alarm_probability", "lead_time_h", "cost", "weight_kg", "baseline",
               "description"});
  Algorithm a;
  a.id = Id(n);
  a.name = n.Get<std::string>("name", a.id);
  a.type = ParseEnum<AlgorithmType>(n.Child("type"), {{"bit", AlgorithmType::kBit},
                                                      {"diagnostic", AlgorithmType::kDiagnostic},
                                                      {"prognostic", AlgorithmType::kPrognostic}});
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
  a.key = Key(n);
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
  t.key = Key(n);
  return t;
}

RiskRegion ParseRegion(const Node& n) {
  return ParseEnum<RiskRegion>(
      n, {{"low", RiskRegion::kLow}, {"medium", RiskRegion::kMedium}, {"high", RiskRegion::kHigh}});
}

void ParseSettings(const Node& n, ModelSettings* s) {
  n.CheckKeys({"criticality", "reliability", "coverage", "trade"});
  if (auto c = n.Optional("criticality")) {
    c->CheckKeys({"operating_time_h", "reference_time_h", "occurrence", "risk_matrix"});
    if (c->Has("operating_time_h")) s->operating_time_h = c->RequirePositive("operating_time_h");
    if (c->Has("reference_time_h")) s->reference_time_h = c->RequirePositive("reference_time_h");
    if (auto o = c->Optional("occurrence")) {
      o->CheckKeys({"method", "levels"});
      if (auto m = o->Optional("method")) {
        s->occurrence_method =
            ParseEnum<OccurrenceMethod>(*m, {{"rate_limits", OccurrenceMethod::kRateLimits},
                                             {"mil1629a", OccurrenceMethod::kMil1629a}});
      }
      if (auto lv = o->Optional("levels")) {
        double previous = INFINITY;
        for (const Node& item : lv->Items()) {
          item.CheckKeys({"name", "label", "min"});
          OccurrenceLevel level;
          level.name = item.Require<std::string>("name");
          level.label = item.Get<std::string>("label", level.name);
          const Node mn = item.Child("min");
          level.min = mn.As<double>();
          if (!(level.min >= 0) || !(level.min < previous)) {
            throw mn.Error("levels must be listed most frequent first with decreasing min >= 0");
          }
          previous = level.min;
          s->levels.push_back(level);
        }
        if (s->levels.empty()) throw lv->Error("at least one occurrence level is needed");
        if (s->levels.back().min != 0.0) {
          throw lv->Error("the last (least frequent) level must have min: 0");
        }
      }
    }
    if (auto r = c->Optional("risk_matrix")) {
      r->CheckKeys({"1", "2", "3", "4"});
      s->risk.assign(4, {});
      for (int sev = 1; sev <= 4; ++sev) {
        const Node row = r->Child(std::to_string(sev));
        for (const Node& cell : row.Items()) s->risk[sev - 1].push_back(ParseRegion(cell));
        if (sev > 1 && s->risk[sev - 1].size() != s->risk[0].size()) {
          throw row.Error("every severity row needs one region per occurrence level");
        }
      }
    }
  }
  if (auto r = n.Optional("reliability")) {
    r->CheckKeys({"horizon_h", "steps"});
    if (r->Has("horizon_h")) s->reliability_horizon_h = r->RequirePositive("horizon_h");
    if (auto st = r->Optional("steps")) {
      s->reliability_steps = st->As<int>();
      if (s->reliability_steps < 1 || s->reliability_steps > 10000) {
        throw st->Error("steps must be in [1, 10000]");
      }
    }
  }
  if (auto c = n.Optional("coverage")) {
    c->CheckKeys({"required_lead_time_h", "critical", "other"});
    if (c->Has("required_lead_time_h")) {
      s->required_lead_time_h = c->RequirePositive("required_lead_time_h");
    }
    auto thresholds = [](const Node& t, double* ok, double* warning) {
      t.CheckKeys({"ok", "warning"});
      *ok = t.RequireInRange("ok", 0.0, 1.0);
      *warning = t.RequireInRange("warning", 0.0, 1.0);
      if (!(*warning <= *ok)) throw t.Child("warning").Error("warning threshold must be <= ok");
    };
    if (auto t = c->Optional("critical")) thresholds(*t, &s->critical_ok, &s->critical_warning);
    if (auto t = c->Optional("other")) thresholds(*t, &s->other_ok, &s->other_warning);
  }
  if (auto t = n.Optional("trade")) {
    t->CheckKeys({"budget_cost", "budget_weight_kg", "weights"});
    s->budget_cost = NonNegative(*t, "budget_cost", 0.0);
    s->budget_weight_kg = NonNegative(*t, "budget_weight_kg", 0.0);
    if (auto w = t->Optional("weights")) {
      w->CheckKeys({"detection", "isolation", "coverage"});
      s->weight_detection = NonNegative(*w, "detection", s->weight_detection);
      s->weight_isolation = NonNegative(*w, "isolation", s->weight_isolation);
      s->weight_coverage = NonNegative(*w, "coverage", s->weight_coverage);
    }
  }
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
      if (!fs::exists(full))
        throw inc.Error(fmt::format("included file '{}' not found", full.string()));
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

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Num(double v) { return fmt::format("{}", v); }

std::string IdList(const std::vector<Ref>& refs) {
  std::vector<std::string> ids;
  ids.reserve(refs.size());
  for (const Ref& r : refs) ids.push_back(r.id);
  return fmt::format("[{}]", fmt::join(ids, ", "));
}

}  // namespace

std::string ModelToYaml(const Model& m) {
  std::string o;
  o.reserve(256 * (m.failure_modes.size() + m.blocks.size() + 16));
  o += fmt::format("model:\n  name: {}\n  description: {}\n", Quote(m.name), Quote(m.description));
  o += "blocks:\n";
  for (const Block& b : m.blocks) {
    o += fmt::format("  - {{id: {}, name: {}", b.id, Quote(b.name));
    if (b.parent) o += fmt::format(", parent: {}", b.parent->id);
    if (b.lru) o += ", lru: true";
    o += "}\n";
  }
  if (!m.connections.empty()) o += "connections:\n";
  for (const Connection& c : m.connections) {
    o += fmt::format("  - {{from: {}, to: {}, type: {}}}\n", c.from.id, c.to.id, ToString(c.type));
  }
  o += "failure_modes:\n";
  for (const FailureMode& f : m.failure_modes) {
    o += fmt::format("  - {{id: {}, block: {}, severity: {}", f.id, f.block.id, f.severity);
    if (f.life.weibull) {
      o += fmt::format(", weibull: {{shape: {}, scale_h: {}}}", Num(f.life.shape),
                       Num(f.life.scale_h));
    } else {
      o += fmt::format(", rate: {}", Num(f.life.rate_per_mh));
    }
    if (f.mode_ratio != 1.0) o += fmt::format(", mode_ratio: {}", Num(f.mode_ratio));
    if (f.effect_probability != 1.0) {
      o += fmt::format(", effect_probability: {}", Num(f.effect_probability));
    }
    if (f.safety_critical) o += ", safety_critical: true";
    if (f.flight_critical) o += ", flight_critical: true";
    if (!f.causes.empty()) o += ", causes: " + IdList(f.causes);
    if (!f.symptoms.empty()) o += ", symptoms: " + IdList(f.symptoms);
    if (f.simulator) {
      o += fmt::format(", simulator: {{target: {}, kind: {}, severity_range: [{}, {}]}}",
                       f.simulator->target, f.simulator->kind, Num(f.simulator->severity_min),
                       Num(f.simulator->severity_max));
    }
    if (!f.description.empty()) o += ", description: " + Quote(f.description);
    o += "}\n";
  }
  auto events = [&o](const char* key, const std::vector<Event>& list, bool effect) {
    if (list.empty()) return;
    o += fmt::format("{}:\n", key);
    for (const Event& e : list) {
      o += fmt::format("  - {{id: {}", e.id);
      if (e.block) o += fmt::format(", block: {}", e.block->id);
      if (effect) o += fmt::format(", level: {}", ToString(e.level));
      if (!e.leads_to.empty()) o += ", leads_to: " + IdList(e.leads_to);
      if (!e.description.empty()) o += ", description: " + Quote(e.description);
      o += "}\n";
    }
  };
  events("symptoms", m.symptoms, false);
  events("effects", m.effects, true);
  if (!m.sensors.empty()) o += "sensors:\n";
  for (const Sensor& s : m.sensors) {
    o += fmt::format("  - {{id: {}, observes: {}, cost: {}, weight_kg: {}", s.id,
                     IdList(s.observes), Num(s.cost), Num(s.weight_kg));
    if (s.block) o += fmt::format(", block: {}", s.block->id);
    if (s.rate_per_mh > 0) o += fmt::format(", rate: {}", Num(s.rate_per_mh));
    if (s.baseline) o += ", baseline: true";
    o += "}\n";
  }
  if (!m.algorithms.empty()) o += "algorithms:\n";
  for (const Algorithm& a : m.algorithms) {
    o += fmt::format("  - {{id: {}, type: {}, sensors: {}", a.id, ToString(a.type),
                     IdList(a.sensors));
    if (!a.detects.empty()) o += ", detects: " + IdList(a.detects);
    o += fmt::format(", detection_probability: {}, false_alarm_probability: {}",
                     Num(a.detection_probability), Num(a.false_alarm_probability));
    if (a.lead_time_h > 0) o += fmt::format(", lead_time_h: {}", Num(a.lead_time_h));
    if (a.cost > 0) o += fmt::format(", cost: {}", Num(a.cost));
    if (a.weight_kg > 0) o += fmt::format(", weight_kg: {}", Num(a.weight_kg));
    if (a.baseline) o += ", baseline: true";
    o += "}\n";
  }
  if (!m.maintenance.empty()) o += "maintenance:\n";
  for (const MaintenanceTask& t : m.maintenance) {
    o += fmt::format("  - {{id: {}, addresses: {}, lrus: {}, duration_h: {}, cost: {}}}\n", t.id,
                     IdList(t.addresses), IdList(t.lrus), Num(t.duration_h), Num(t.cost));
  }
  return o;
}

}  // namespace emaphm::design
