// Writing a design model as YAML in the documented format (used by `design synth`).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "emaphm/design/model.h"

namespace emaphm::design {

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

void WriteFailureMode(const FailureMode& f, std::string& o) {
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

void WriteEvents(const char* key, const std::vector<Event>& list, bool effect, std::string& o) {
  if (list.empty()) return;
  o += fmt::format("{}:\n", key);
  for (const Event& e : list) {
    o += fmt::format("  - {{id: {}", e.id);
    if (e.block) o += fmt::format(", block: {}", e.block->id);
    if (effect) o += fmt::format(", level: {}", EnumName(e.level));
    if (!e.leads_to.empty()) o += ", leads_to: " + IdList(e.leads_to);
    if (!e.description.empty()) o += ", description: " + Quote(e.description);
    o += "}\n";
  }
}

void WriteTests(const Model& m, std::string& o) {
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
    o += fmt::format("  - {{id: {}, type: {}, sensors: {}", a.id, EnumName(a.type),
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
    o += fmt::format("  - {{from: {}, to: {}, type: {}}}\n", c.from.id, c.to.id, EnumName(c.type));
  }
  o += "failure_modes:\n";
  for (const FailureMode& f : m.failure_modes) WriteFailureMode(f, o);
  WriteEvents("symptoms", m.symptoms, false, o);
  WriteEvents("effects", m.effects, true, o);
  WriteTests(m, o);
  if (!m.maintenance.empty()) o += "maintenance:\n";
  for (const MaintenanceTask& t : m.maintenance) {
    o += fmt::format("  - {{id: {}, addresses: {}, lrus: {}, duration_h: {}, cost: {}}}\n", t.id,
                     IdList(t.addresses), IdList(t.lrus), Num(t.duration_h), Num(t.cost));
  }
  return o;
}

}  // namespace emaphm::design
