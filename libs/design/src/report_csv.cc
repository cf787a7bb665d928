// CSV rendering of design analyses: one table per analysis (columns: docs/design-model.md).
#include <fmt/format.h>

#include "emaphm/design/report.h"

namespace emaphm::design {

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

std::string CriticalityCsv(const CompiledModel& m, const CriticalityResult& c) {
  std::string t = "mode,block,severity,level,region,mode_rate_per_mh,probability,share,cm\n";
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const ModeCriticality& x = c.modes[i];
    t += fmt::format("{},{},{},{},{},{},{},{},{}\n", m.node_id(i), m.block_id(m.mode_block[i]),
                     m.model.failure_modes[i].severity, c.levels[x.level].name, EnumName(x.region),
                     G(x.mode_rate), G(x.probability), G(x.share), G(x.cm));
  }
  return t;
}

/// Long form: series system, sensors, mode, path (path id m1>m2>m3), one row per time.
std::string ReliabilityCsv(const CompiledModel& m, const ReliabilityResult& rel) {
  std::string t = "series,id,block,time_h,reliability\n";
  for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
    t += fmt::format("system,,,{},{}\n", G(rel.times_h[k]), G(rel.system[k]));
  }
  for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
    t += fmt::format("sensors,,,{},{}\n", G(rel.times_h[k]), G(rel.sensors[k]));
  }
  for (int32_t i = 0; i < m.num_modes; ++i) {
    for (std::size_t k = 0; k < rel.times_h.size(); ++k) {
      t += fmt::format("mode,{},{},{},{}\n", m.node_id(i), m.block_id(m.mode_block[i]),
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
      t += fmt::format("path,{},{},{},{}\n", id, m.block_id(p.root_block), G(rel.times_h[k]),
                       G(p.reliability[k]));
    }
  }
  return t;
}

std::string ReachabilityCsv(const CompiledModel& m, const std::vector<ReachabilityResult>& list) {
  std::string t = "target,side,kind,id\n";
  for (const ReachabilityResult& x : list) {
    auto side = [&](const char* name, const ReachSet& s) {
      auto emit = [&](EntityKind kind, const auto& entities, const std::vector<int32_t>& idx) {
        for (int32_t i : idx) {
          t += fmt::format("{},{},{},{}\n", x.target, name, EnumName(kind), entities[i].id);
        }
      };
      emit(EntityKind::kFailureMode, m.model.failure_modes, s.modes);
      emit(EntityKind::kSymptom, m.model.symptoms, s.symptoms);
      emit(EntityKind::kEffect, m.model.effects, s.effects);
      emit(EntityKind::kSensor, m.model.sensors, s.sensors);
      emit(EntityKind::kAlgorithm, m.model.algorithms, s.algorithms);
      emit(EntityKind::kTask, m.model.maintenance, s.tasks);
      emit(EntityKind::kBlock, m.model.blocks, s.blocks);
    };
    side("target", x.at_target);
    side("upstream", x.upstream);
    side("downstream", x.downstream);
  }
  return t;
}

std::string DiagnosabilityCsv(const CompiledModel& m, const DiagnosabilityResult& d) {
  std::string t = "mode,block,lru,group,group_size,group_lrus,detected,tests\n";
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const int32_t g = d.mode_group[i];
    const int32_t b = m.mode_block[i];
    t += fmt::format("{},{},{},{},{},{},{},{}\n", m.node_id(i), m.block_id(b),
                     b >= 0 ? m.block_id(m.block_lru[b]) : "", g,
                     g >= 0 ? d.groups[g].modes.size() : 0, g >= 0 ? d.groups[g].lru_count : 0,
                     g >= 0 ? 1 : 0, g >= 0 ? Joined(m, d.groups[g].tests) : "");
  }
  return t;
}

std::string CoverageCsv(const CompiledModel& m, const CoverageResult& c) {
  std::string t = "mode,area,region,coverage,condition,algorithms\n";
  for (int32_t i : c.by_coverage) {
    const ModeCoverage& x = c.modes[i];
    t += fmt::format("{},{},{},{},{},{}\n", m.node_id(i), x.area, EnumName(x.region), G(x.coverage),
                     EnumName(x.condition), Joined(m, x.algorithms));
  }
  return t;
}

std::string TradeCsv(const CompiledModel& m, const TradeResult& tr) {
  std::string t = "point,cost,weight_kg,detection,isolation,coverage,objective,selected\n";
  auto row = [&](const std::string& name, const TradePoint& p) {
    t += fmt::format("{},{},{},{},{},{},{},{}\n", name, G(p.cost), G(p.weight_kg), G(p.detection),
                     G(p.isolation), G(p.coverage), G(p.objective), Joined(m, p.selected));
  };
  row("none", tr.none);
  row("best", tr.best);
  row("all", tr.all);
  for (std::size_t k = 0; k < tr.pareto.size(); ++k) row(fmt::format("pareto{}", k), tr.pareto[k]);
  for (std::size_t k = 0; k < tr.greedy_path.size(); ++k) {
    row(fmt::format("greedy{}", k), tr.greedy_path[k]);
  }
  return t;
}

}  // namespace

std::string RenderCsv(const CompiledModel& m, const DesignReport& r) {
  std::vector<std::pair<std::string, std::string>> tables;
  if (r.criticality) tables.emplace_back("criticality", CriticalityCsv(m, *r.criticality));
  if (r.reliability) tables.emplace_back("reliability", ReliabilityCsv(m, *r.reliability));
  if (!r.reachability.empty()) {
    tables.emplace_back("reachability", ReachabilityCsv(m, r.reachability));
  }
  if (r.diagnosability) {
    tables.emplace_back("diagnosability", DiagnosabilityCsv(m, *r.diagnosability));
  }
  if (r.coverage) tables.emplace_back("coverage", CoverageCsv(m, *r.coverage));
  if (r.trade) tables.emplace_back("trade", TradeCsv(m, *r.trade));
  if (tables.size() == 1) return tables.front().second;
  std::string out;
  for (std::size_t k = 0; k < tables.size(); ++k) {
    if (k) out += '\n';
    out += fmt::format("# {}\n{}", tables[k].first, tables[k].second);
  }
  return out;
}

}  // namespace emaphm::design
