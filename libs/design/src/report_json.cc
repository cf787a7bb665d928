// JSON rendering of design analyses (schema emaphm.design.analysis/1: docs/design-model.md).
#include "emaphm/design/report_json.h"

#include <algorithm>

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

/// The criticality matrix cell by cell: severity, level, region and the modes in the cell.
Json MatrixJson(const CompiledModel& m, const std::vector<OccurrenceLevel>& levels,
                const std::vector<std::vector<RiskRegion>>& risk,
                const std::vector<std::vector<std::vector<int32_t>>>& cells) {
  Json matrix = Json::array();
  for (std::size_t s = 0; s < cells.size(); ++s) {
    for (std::size_t l = 0; l < levels.size(); ++l) {
      matrix.push_back({{"severity", s + 1},
                        {"level", levels[l].name},
                        {"region", EnumName(risk[s][l])},
                        {"modes", Ids(m, cells[s][l])}});
    }
  }
  return matrix;
}

Json CriticalityJson(const CompiledModel& m, const CriticalityResult& c) {
  Json j;
  j["operating_time_h"] = c.operating_time_h;
  j["method"] = EnumName(c.method);
  j["levels"] = Json::array();
  for (const OccurrenceLevel& l : c.levels) {
    j["levels"].push_back({{"name", l.name}, {"label", l.label}, {"min", l.min}});
  }
  j["risk_matrix"] = Json::array();
  for (const auto& row : c.risk) {
    Json r = Json::array();
    for (RiskRegion x : row) r.push_back(EnumName(x));
    j["risk_matrix"].push_back(r);
  }
  j["modes"] = Json::array();
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const ModeCriticality& x = c.modes[i];
    const FailureMode& f = m.model.failure_modes[i];
    j["modes"].push_back({{"id", f.id},
                          {"block", m.block_id(m.mode_block[i])},
                          {"severity", f.severity},
                          {"mode_rate_per_mh", x.mode_rate},
                          {"probability", x.probability},
                          {"share", x.share},
                          {"cm", x.cm},
                          {"level", c.levels[x.level].name},
                          {"region", EnumName(x.region)}});
  }
  j["matrix"] = MatrixJson(m, c.levels, c.risk, c.cells);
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
        {{"id", m.node_id(i)}, {"block", m.block_id(m.mode_block[i])}, {"reliability", v}});
  }
  j["total_paths"] = r.total_paths;
  j["paths_truncated"] = r.paths_truncated;
  j["paths"] = Json::array();
  for (const FaultPath& p : r.paths) {
    j["paths"].push_back({{"root_block", m.block_id(p.root_block)},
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
      gj["split"] = {{"kind", EnumName(m.kind(g.split_node))},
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
  j["matrix"] = MatrixJson(m, c.levels, c.risk, c.cells);
  j["modes"] = Json::array();
  for (int32_t i : c.by_coverage) {
    const ModeCoverage& x = c.modes[i];
    j["modes"].push_back({{"id", m.node_id(i)},
                          {"coverage", x.coverage},
                          {"area", x.area},
                          {"region", EnumName(x.region)},
                          {"condition", EnumName(x.condition)},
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
  j["method"] = EnumName(t.method);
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
                                   {"kind", EnumName(x.target_kind)},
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

std::string RenderJson(const CompiledModel& m, const DesignReport& r) {
  return ToJson(m, r).dump(2) + "\n";
}

}  // namespace emaphm::design
