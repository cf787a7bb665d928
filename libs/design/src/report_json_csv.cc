// JSON and CSV rendering of design analyses (schema: docs/design-model.md).
#include <fmt/format.h>

#include <algorithm>

#include "emaphm/design/report.h"

namespace emaphm::design {

namespace {

using Json = nlohmann::ordered_json;

Json Ids(const CompiledModel& m, const std::vector<int32_t>& nodes) {
  Json a = Json::array();
  for (int32_t v : nodes) a.push_back(m.node_id(v));
  return a;
}

Json TestIds(const CompiledModel& m, const std::vector<int32_t>& tests) {
  Json a = Json::array();
  for (int32_t t : tests) a.push_back(m.test_id(t));
  return a;
}

template <typename List>
Json EntityIds(const List& list, const std::vector<int32_t>& idx) {
  Json a = Json::array();
  for (int32_t i : idx) a.push_back(list[i].id);
  return a;
}

std::string BlockId(const CompiledModel& m, int32_t b) {
  return b >= 0 ? m.model.blocks[b].id : std::string();
}

Json CriticalityJson(const CompiledModel& m, const CriticalityResult& c) {
  Json j;
  j["operating_time_h"] = c.operating_time_h;
  j["method"] = c.method == OccurrenceMethod::kMil1629a ? "mil1629a" : "rate_limits";
  j["levels"] = Json::array();
  for (const OccurrenceLevel& l : c.levels) {
    j["levels"].push_back({{"name", l.name}, {"label", l.label}, {"min", l.min}});
  }
  j["risk_matrix"] = Json::array();
  for (const auto& row : c.risk) {
    Json r = Json::array();
    for (RiskRegion x : row) r.push_back(ToString(x));
    j["risk_matrix"].push_back(r);
  }
  j["modes"] = Json::array();
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const ModeCriticality& x = c.modes[i];
    const FailureMode& f = m.model.failure_modes[i];
    j["modes"].push_back({{"id", f.id},
                          {"block", BlockId(m, m.mode_block[i])},
                          {"severity", f.severity},
                          {"mode_rate_per_mh", x.mode_rate},
                          {"probability", x.probability},
                          {"share", x.share},
                          {"cm", x.cm},
                          {"level", c.levels[x.level].name},
                          {"region", ToString(x.region)}});
  }
  j["matrix"] = Json::array();
  for (int s = 0; s < 4; ++s) {
    for (std::size_t l = 0; l < c.levels.size(); ++l) {
      j["matrix"].push_back({{"severity", s + 1},
                             {"level", c.levels[l].name},
                             {"region", ToString(c.risk[s][l])},
                             {"modes", Ids(m, c.cells[s][l])}});
    }
  }
  j["items"] = Json::array();
  for (int32_t b = 0; b < m.num_blocks(); ++b) {
    const auto& cr = c.item[b];
    if (cr[0] + cr[1] + cr[2] + cr[3] <= 0) continue;
    j["items"].push_back({{"block", m.model.blocks[b].id}, {"cr", {cr[0], cr[1], cr[2], cr[3]}}});
  }
  j["high_risk"] = Ids(m, c.high_risk);
  j["medium_risk"] = Ids(m, c.medium_risk);
  return j;
}

Json ReliabilityJson(const CompiledModel& m, const ReliabilityResult& r) {
  Json j;
  j["times_h"] = r.times_h;
  j["system"] = r.system;
  j["sensors"] = r.sensors;
  j["modes"] = Json::array();
  const std::size_t nt = r.times_h.size();
  for (int32_t i = 0; i < m.num_modes; ++i) {
    std::vector<double> v(r.mode_reliability.begin() + static_cast<std::ptrdiff_t>(i * nt),
                          r.mode_reliability.begin() + static_cast<std::ptrdiff_t>((i + 1) * nt));
    j["modes"].push_back(
        {{"id", m.node_id(i)}, {"block", BlockId(m, m.mode_block[i])}, {"reliability", v}});
  }
  j["total_paths"] = r.total_paths;
  j["paths_truncated"] = r.paths_truncated;
  j["paths"] = Json::array();
  for (const FaultPath& p : r.paths) {
    j["paths"].push_back({{"root_block", BlockId(m, p.root_block)},
                          {"modes", Ids(m, p.modes)},
                          {"reliability", p.reliability}});
  }
  return j;
}

Json ReachSetJson(const CompiledModel& m, const ReachSet& s) {
  return Json{{"failure_modes", EntityIds(m.model.failure_modes, s.modes)},
              {"symptoms", EntityIds(m.model.symptoms, s.symptoms)},
              {"effects", EntityIds(m.model.effects, s.effects)},
              {"sensors", EntityIds(m.model.sensors, s.sensors)},
              {"algorithms", EntityIds(m.model.algorithms, s.algorithms)},
              {"maintenance", EntityIds(m.model.maintenance, s.tasks)},
              {"blocks", EntityIds(m.model.blocks, s.blocks)}};
}

const char* KindName(const CompiledModel& m, int32_t v) {
  switch (m.kind(v)) {
    case NodeKind::kFailureMode:
      return "failure_mode";
    case NodeKind::kSymptom:
      return "symptom";
    case NodeKind::kEffect:
      return "effect";
  }
  return "?";
}

Json DiagnosabilityJson(const CompiledModel& m, const DiagnosabilityResult& d) {
  Json j;
  j["tests_used"] = d.tests_used;
  j["detection"] = d.detection;
  j["detection_weighted"] = d.detection_weighted;
  j["detection_expected_weighted"] = d.detection_expected_weighted;
  auto three = [](const std::array<double, 3>& a) {
    return Json{{"le1", a[0]}, {"le2", a[1]}, {"le3", a[2]}};
  };
  j["isolation"] = {{"mode", three(d.isolation_mode)},
                    {"mode_weighted", three(d.isolation_mode_weighted)},
                    {"lru", three(d.isolation_lru)},
                    {"lru_weighted", three(d.isolation_lru_weighted)}};
  j["groups"] = Json::array();
  for (const AmbiguityGroup& g : d.groups) {
    Json gj{{"modes", Ids(m, g.modes)},
            {"tests", TestIds(m, g.tests)},
            {"lrus", g.lru_count},
            {"weight", g.weight}};
    if (g.split_node >= 0) {
      gj["split"] = {{"kind", KindName(m, g.split_node)},
                     {"id", m.node_id(g.split_node)},
                     {"reached_by", g.split_count}};
    } else {
      gj["split"] = nullptr;
    }
    j["groups"].push_back(std::move(gj));
  }
  j["undetected"] = Ids(m, d.undetected);
  j["split_search_truncated"] = d.split_search_truncated;
  return j;
}

Json CoverageJson(const CompiledModel& m, const CoverageResult& c) {
  Json j;
  j["mean_weighted"] = c.mean_weighted;
  static const char* kAreas[] = {"sc", "fc", "-"};
  Json counts;
  for (int a = 0; a < 3; ++a) {
    counts[kAreas[a]] = {
        {"ok", c.counts[a][0]}, {"warning", c.counts[a][1]}, {"alarm", c.counts[a][2]}};
  }
  j["counts"] = counts;
  j["matrix"] = Json::array();
  for (std::size_t s = 0; s < c.cells.size(); ++s) {
    for (std::size_t l = 0; l < c.levels.size(); ++l) {
      j["matrix"].push_back({{"severity", s + 1},
                             {"level", c.levels[l].name},
                             {"region", ToString(c.risk[s][l])},
                             {"modes", Ids(m, c.cells[s][l])}});
    }
  }
  j["modes"] = Json::array();
  for (int32_t i : c.by_coverage) {
    const ModeCoverage& x = c.modes[i];
    j["modes"].push_back({{"id", m.node_id(i)},
                          {"coverage", x.coverage},
                          {"area", x.area},
                          {"region", ToString(x.region)},
                          {"condition", ToString(x.condition)},
                          {"algorithms", TestIds(m, x.algorithms)}});
  }
  return j;
}

Json PointJson(const CompiledModel& m, const TradePoint& p) {
  return Json{{"selected", TestIds(m, p.selected)},
              {"cost", p.cost},
              {"weight_kg", p.weight_kg},
              {"detection", p.detection},
              {"isolation", p.isolation},
              {"coverage", p.coverage},
              {"objective", p.objective}};
}

Json TradeJson(const CompiledModel& m, const TradeResult& t) {
  Json j;
  j["method"] = ToString(t.method);
  j["candidates"] = TestIds(m, t.candidates);
  j["baseline"] = TestIds(m, t.baseline);
  j["none"] = PointJson(m, t.none);
  j["best"] = PointJson(m, t.best);
  j["all"] = PointJson(m, t.all);
  j["pareto"] = Json::array();
  for (const TradePoint& p : t.pareto) j["pareto"].push_back(PointJson(m, p));
  j["greedy_path"] = Json::array();
  for (const TradePoint& p : t.greedy_path) j["greedy_path"].push_back(PointJson(m, p));
  j["evaluations"] = t.evaluations;
  return j;
}

}  // namespace

nlohmann::ordered_json ToJson(const CompiledModel& m, const DesignReport& r) {
  Json j;
  j["schema"] = "emaphm.design.analysis/1";
  j["model"] = {{"name", m.model.name},
                {"files", m.model.files},
                {"counts",
                 {{"blocks", m.num_blocks()},
                  {"connections", m.model.connections.size()},
                  {"failure_modes", m.num_modes},
                  {"symptoms", m.num_symptoms},
                  {"effects", m.num_effects},
                  {"sensors", m.num_sensors},
                  {"algorithms", m.num_algorithms},
                  {"maintenance", m.num_tasks},
                  {"causal_links", m.causal_out.cols.size()}}}};
  if (r.criticality) j["criticality"] = CriticalityJson(m, *r.criticality);
  if (r.reliability) j["reliability"] = ReliabilityJson(m, *r.reliability);
  if (!r.reachability.empty()) {
    j["reachability"] = Json::array();
    for (const ReachabilityResult& x : r.reachability) {
      j["reachability"].push_back({{"target", x.target},
                                   {"kind", x.target_kind},
                                   {"at_target", ReachSetJson(m, x.at_target)},
                                   {"upstream", ReachSetJson(m, x.upstream)},
                                   {"downstream", ReachSetJson(m, x.downstream)}});
    }
  }
  if (r.diagnosability) j["diagnosability"] = DiagnosabilityJson(m, *r.diagnosability);
  if (r.coverage) j["coverage"] = CoverageJson(m, *r.coverage);
  if (r.trade) j["trade"] = TradeJson(m, *r.trade);
  return j;
}

// ---------------------------------------------------------------------------------------------
// CSV

namespace {

std::string G(double v) { return fmt::format("{:.10g}", v); }

std::string Joined(const CompiledModel& m, const std::vector<int32_t>& tests) {
  std::string s;
  for (std::size_t k = 0; k < tests.size(); ++k) {
    if (k) s += ';';
    s += m.test_id(tests[k]);
  }
  return s;
}

}  // namespace

std::string RenderCsv(const CompiledModel& m, const DesignReport& r) {
  std::vector<std::pair<std::string, std::string>> tables;
  if (r.criticality) {
    const CriticalityResult& c = *r.criticality;
    std::string t = "mode,block,severity,level,region,mode_rate_per_mh,probability,share,cm\n";
    for (int32_t i = 0; i < m.num_modes; ++i) {
      const ModeCriticality& x = c.modes[i];
      t += fmt::format("{},{},{},{},{},{},{},{},{}\n", m.node_id(i), BlockId(m, m.mode_block[i]),
                       m.model.failure_modes[i].severity, c.levels[x.level].name,
                       ToString(x.region), G(x.mode_rate), G(x.probability), G(x.share), G(x.cm));
    }
    tables.emplace_back("criticality", std::move(t));
  }
  if (r.reliability) {
    const ReliabilityResult& rel = *r.reliability;
    std::string t = "series,id,block,time_h,reliability\n";
    for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
      t += fmt::format("system,,,{},{}\n", G(rel.times_h[k]), G(rel.system[k]));
    }
    for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
      t += fmt::format("sensors,,,{},{}\n", G(rel.times_h[k]), G(rel.sensors[k]));
    }
    for (int32_t i = 0; i < m.num_modes; ++i) {
      for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
        t += fmt::format("mode,{},{},{},{}\n", m.node_id(i), BlockId(m, m.mode_block[i]),
                         G(rel.times_h[k]), G(rel.mode(i, k)));
      }
    }
    for (const FaultPath& p : rel.paths) {
      std::string id;
      for (std::size_t q = 0; q < p.modes.size(); ++q) {
        if (q) id += '>';
        id += m.node_id(p.modes[q]);
      }
      for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
        t += fmt::format("path,{},{},{},{}\n", id, BlockId(m, p.root_block), G(rel.times_h[k]),
                         G(p.reliability[k]));
      }
    }
    tables.emplace_back("reliability", std::move(t));
  }
  if (!r.reachability.empty()) {
    std::string t = "target,side,kind,id\n";
    for (const ReachabilityResult& x : r.reachability) {
      auto side = [&](const char* name, const ReachSet& s) {
        auto emit = [&](const char* kind, const auto& list, const std::vector<int32_t>& idx) {
          for (int32_t i : idx) t += fmt::format("{},{},{},{}\n", x.target, name, kind, list[i].id);
        };
        emit("failure_mode", m.model.failure_modes, s.modes);
        emit("symptom", m.model.symptoms, s.symptoms);
        emit("effect", m.model.effects, s.effects);
        emit("sensor", m.model.sensors, s.sensors);
        emit("algorithm", m.model.algorithms, s.algorithms);
        emit("maintenance", m.model.maintenance, s.tasks);
        emit("block", m.model.blocks, s.blocks);
      };
      side("target", x.at_target);
      side("upstream", x.upstream);
      side("downstream", x.downstream);
    }
    tables.emplace_back("reachability", std::move(t));
  }
  if (r.diagnosability) {
    const DiagnosabilityResult& d = *r.diagnosability;
    std::string t = "mode,block,lru,group,group_size,group_lrus,detected,tests\n";
    for (int32_t i = 0; i < m.num_modes; ++i) {
      const int32_t g = d.mode_group[i];
      const int32_t b = m.mode_block[i];
      t += fmt::format("{},{},{},{},{},{},{},{}\n", m.node_id(i), BlockId(m, b),
                       b >= 0 ? BlockId(m, m.block_lru[b]) : "", g,
                       g >= 0 ? d.groups[g].modes.size() : 0, g >= 0 ? d.groups[g].lru_count : 0,
                       g >= 0 ? 1 : 0, g >= 0 ? Joined(m, d.groups[g].tests) : "");
    }
    tables.emplace_back("diagnosability", std::move(t));
  }
  if (r.coverage) {
    const CoverageResult& c = *r.coverage;
    std::string t = "mode,area,region,coverage,condition,algorithms\n";
    for (int32_t i : c.by_coverage) {
      const ModeCoverage& x = c.modes[i];
      t += fmt::format("{},{},{},{},{},{}\n", m.node_id(i), x.area, ToString(x.region),
                       G(x.coverage), ToString(x.condition), Joined(m, x.algorithms));
    }
    tables.emplace_back("coverage", std::move(t));
  }
  if (r.trade) {
    const TradeResult& tr = *r.trade;
    std::string t = "point,cost,weight_kg,detection,isolation,coverage,objective,selected\n";
    auto row = [&](const std::string& name, const TradePoint& p) {
      t += fmt::format("{},{},{},{},{},{},{},{}\n", name, G(p.cost), G(p.weight_kg), G(p.detection),
                       G(p.isolation), G(p.coverage), G(p.objective), Joined(m, p.selected));
    };
    row("none", tr.none);
    row("best", tr.best);
    row("all", tr.all);
    for (std::size_t k = 0; k < tr.pareto.size(); ++k)
      row(fmt::format("pareto{}", k), tr.pareto[k]);
    for (std::size_t k = 0; k < tr.greedy_path.size(); ++k) {
      row(fmt::format("greedy{}", k), tr.greedy_path[k]);
    }
    tables.emplace_back("trade", std::move(t));
  }
  if (tables.size() == 1) return tables.front().second;
  std::string out;
  for (std::size_t k = 0; k < tables.size(); ++k) {
    if (k) out += '\n';
    out += fmt::format("# {}\n{}", tables[k].first, tables[k].second);
  }
  return out;
}

}  // namespace emaphm::design
