// Readable terminal tables for design analyses (docs/design-model.md, "Output").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "emaphm/design/report.h"

namespace emaphm::design {

namespace {

constexpr std::size_t kMaxList = 25;  // longest list printed in full in a table

const char* Roman(int severity) {
  static const char* kRoman[] = {"I", "II", "III", "IV"};
  return kRoman[std::clamp(severity, 1, 4) - 1];
}

const char* SeverityName(int severity) {
  static const char* kNames[] = {"catastrophic", "critical", "marginal", "minor"};
  return kNames[std::clamp(severity, 1, 4) - 1];
}

char RegionLetter(RiskRegion r) {
  return r == RiskRegion::kHigh ? 'H' : r == RiskRegion::kMedium ? 'M' : 'L';
}

std::string Percent(double x) { return fmt::format("{:5.1f}%", 100.0 * x); }

template <typename F>
std::string ListOf(std::size_t n, F name, std::size_t max = kMaxList) {
  std::string s;
  for (std::size_t k = 0; k < std::min(n, max); ++k) {
    if (k) s += ", ";
    s += name(k);
  }
  if (n > max) s += fmt::format(", ... ({} more)", n - max);
  if (n == 0) s = "-";
  return s;
}

std::string Rule(std::size_t n) { return std::string(n, '-') + "\n"; }

std::string CriticalityGrid(const CriticalityResult& c, const CompiledModel* m_with_ids) {
  // Rows: severity I..IV; columns: occurrence levels. Each cell: region letter and count
  // (or the mode ids when m_with_ids is given).
  std::string o;
  const std::size_t nl = c.levels.size();
  // Wide enough for the longest mode id in the grid, so that no two ids print alike.
  int width = m_with_ids ? 28 : 13;
  if (m_with_ids) {
    for (const auto& row : c.cells) {
      for (const auto& cell : row) {
        for (const auto mode : cell) {
          width = std::max(width, static_cast<int>(m_with_ids->node_id(mode).size()) + 2);
        }
      }
    }
  }
  o += fmt::format("{:<18}", "severity \\ level");
  for (std::size_t l = 0; l < nl; ++l) {
    o += fmt::format("| {:<{}}",
                     fmt::format("{} {}", c.levels[l].name, c.levels[l].label)
                         .substr(0, static_cast<std::size_t>(width - 1)),
                     width - 1);
  }
  o += "\n" + Rule(18 + nl * static_cast<std::size_t>(width + 1));
  for (int s = 0; s < 4; ++s) {
    std::vector<std::vector<std::string>> cell_lines(nl);
    std::size_t lines = 1;
    for (std::size_t l = 0; l < nl; ++l) {
      const auto& modes = c.cells[s][l];
      const std::string head = fmt::format("[{}] {}", RegionLetter(c.risk[s][l]), modes.size());
      cell_lines[l].push_back(head);
      if (m_with_ids) {
        for (std::size_t k = 0; k < modes.size(); ++k) {
          if (k == 8 && modes.size() > 9) {
            cell_lines[l].push_back(fmt::format("... {} more", modes.size() - 8));
            break;
          }
          cell_lines[l].push_back(m_with_ids->node_id(modes[k]).substr(0, width - 2));
        }
      }
      lines = std::max(lines, cell_lines[l].size());
    }
    for (std::size_t line = 0; line < lines; ++line) {
      o += line == 0 ? fmt::format("{:<4}{:<14}", Roman(s + 1), SeverityName(s + 1))
                     : std::string(18, ' ');
      for (std::size_t l = 0; l < nl; ++l) {
        const std::string text = line < cell_lines[l].size() ? cell_lines[l][line] : "";
        o += fmt::format("| {:<{}}", text, width - 1);
      }
      o += "\n";
    }
    if (m_with_ids) o += Rule(18 + nl * static_cast<std::size_t>(width + 1));
  }
  o += "[H] high, [M] medium, [L] low risk region; numbers are failure-mode counts\n";
  return o;
}

void CriticalityTable(const CompiledModel& m, const CriticalityResult& c, std::string& o) {
  o += fmt::format(
      "CRITICALITY  (MIL-STD-1629A; t = {} h; occurrence by {})\n\n", c.operating_time_h,
      c.method == OccurrenceMethod::kMil1629a ? "share of the failure probability"
                                              : "mode failure rate alpha*lambda_p per 10^6 h");
  o += "occurrence levels: ";
  for (std::size_t l = 0; l < c.levels.size(); ++l) {
    if (l) o += ", ";
    o += fmt::format("{} >= {}", c.levels[l].name, c.levels[l].min);
  }
  o += "\n\n" + CriticalityGrid(c, nullptr) + "\n";
  o += fmt::format("High-risk failure modes ({}), by decreasing Cm = beta*alpha*lambda_p*t:\n",
                   c.high_risk.size());
  o += fmt::format("  {:<34} {:<22} {:>4} {:>5} {:>12} {:>12}\n", "failure mode", "block", "sev",
                   "level", "rate/1e6h", "Cm");
  for (std::size_t k = 0; k < std::min(c.high_risk.size(), std::size_t{40}); ++k) {
    const int32_t i = c.high_risk[k];
    const ModeCriticality& x = c.modes[i];
    o += fmt::format("  {:<34} {:<22} {:>4} {:>5} {:>12.4g} {:>12.4g}\n", m.node_id(i),
                     m.block_id(m.mode_block[i]), Roman(m.model.failure_modes[i].severity),
                     c.levels[x.level].name, x.mode_rate, x.cm);
  }
  if (c.high_risk.size() > 40) o += fmt::format("  ... ({} more)\n", c.high_risk.size() - 40);
  o += fmt::format(
      "Medium-risk failure modes ({}): {}\n", c.medium_risk.size(),
      ListOf(c.medium_risk.size(), [&](std::size_t k) { return m.node_id(c.medium_risk[k]); }));
  // Item criticality: the blocks with the largest total.
  std::vector<int32_t> blocks;
  for (int32_t b = 0; b < m.num_blocks(); ++b) {
    const auto& cr = c.item[b];
    if (cr[0] + cr[1] + cr[2] + cr[3] > 0) blocks.push_back(b);
  }
  std::stable_sort(blocks.begin(), blocks.end(), [&](int32_t a, int32_t b) {
    const auto& x = c.item[a];
    const auto& y = c.item[b];
    return x[0] + x[1] + x[2] + x[3] > y[0] + y[1] + y[2] + y[3];
  });
  o += "\nItem criticality Cr (sum of Cm per severity class), largest first:\n";
  o += fmt::format("  {:<28} {:>11} {:>11} {:>11} {:>11}\n", "block", "I", "II", "III", "IV");
  for (std::size_t k = 0; k < std::min(blocks.size(), std::size_t{15}); ++k) {
    const auto& cr = c.item[blocks[k]];
    o += fmt::format("  {:<28} {:>11.4g} {:>11.4g} {:>11.4g} {:>11.4g}\n",
                     m.model.blocks[blocks[k]].id, cr[0], cr[1], cr[2], cr[3]);
  }
  o += "\n";
}

void ReliabilityTable(const CompiledModel& m, const ReliabilityResult& r, std::string& o) {
  // At most 11 grid columns, evenly picked.
  const std::size_t nt = r.times_h.size();
  std::vector<std::size_t> cols;
  const std::size_t ncol = std::min<std::size_t>(nt, 11);
  for (std::size_t k = 0; k < ncol; ++k) cols.push_back(ncol == 1 ? 0 : k * (nt - 1) / (ncol - 1));
  o += "RELIABILITY  R(t) = exp(-H(t)); fault paths combine their modes in series\n\n";
  // The name column fits the longest path shown, so that no two paths print alike.
  const auto path_name = [&](const FaultPath& p) {
    std::string name = "  ";
    for (std::size_t j = 0; j < p.modes.size(); ++j) {
      if (j) name += ">";
      name += m.node_id(p.modes[j]);
    }
    return name;
  };
  std::size_t name_width = 44;
  for (std::size_t q = 0; q < std::min<std::size_t>(r.paths.size(), 60); ++q) {
    name_width = std::max(name_width, path_name(r.paths[q]).size());
  }
  auto header = [&](const char* first) {
    o += fmt::format("  {:<{}}", first, name_width);
    for (std::size_t k : cols) o += fmt::format(" {:>9}", fmt::format("{:g}h", r.times_h[k]));
    o += "\n";
  };
  auto row = [&](const std::string& name, auto value) {
    o += fmt::format("  {:<{}}", name, name_width);
    for (std::size_t k : cols) o += fmt::format(" {:>9.5f}", value(k));
    o += "\n";
  };
  header("");
  row("system (all failure modes)", [&](std::size_t k) { return r.system[k]; });
  row("PHM sensors (own failures)", [&](std::size_t k) { return r.sensors[k]; });
  o += fmt::format("\nFault paths by root block ({} of {}{}), least reliable first per block:\n",
                   r.paths.size(), r.total_paths, r.paths_truncated ? ", truncated" : "");
  header("path");
  // Group: paths are already sorted by root block; within each block, least reliable first.
  std::size_t shown = 0;
  for (std::size_t k = 0; k < r.paths.size() && shown < 60;) {
    std::size_t end = k;
    while (end < r.paths.size() && r.paths[end].root_block == r.paths[k].root_block) ++end;
    std::vector<std::size_t> idx;
    for (std::size_t q = k; q < end; ++q) idx.push_back(q);
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return r.paths[a].reliability.back() < r.paths[b].reliability.back();
    });
    o += fmt::format("  [{}]\n", r.paths[k].root_block >= 0
                                     ? m.model.blocks[r.paths[k].root_block].id
                                     : std::string("?"));
    for (std::size_t q : idx) {
      if (shown++ >= 60) break;
      const FaultPath& p = r.paths[q];
      row(path_name(p), [&](std::size_t kk) { return p.reliability[kk]; });
    }
    k = end;
  }
  if (r.paths.size() > shown) o += fmt::format("  ... ({} more paths)\n", r.paths.size() - shown);
  o += "\n";
}

void ReachSetTable(const CompiledModel& m, const char* title, const ReachSet& s, std::string& o) {
  o += fmt::format("  {}:\n", title);
  auto line = [&](const char* what, const auto& list, const std::vector<int32_t>& idx) {
    o += fmt::format("    {:<14} {}\n", what,
                     ListOf(idx.size(), [&](std::size_t k) { return list[idx[k]].id; }));
  };
  line("failure modes", m.model.failure_modes, s.modes);
  line("symptoms", m.model.symptoms, s.symptoms);
  line("effects", m.model.effects, s.effects);
  line("sensors", m.model.sensors, s.sensors);
  line("algorithms", m.model.algorithms, s.algorithms);
  line("maintenance", m.model.maintenance, s.tasks);
}

void DiagnosabilityTable(const CompiledModel& m, const DiagnosabilityResult& d, std::string& o) {
  o += fmt::format("DIAGNOSABILITY  ({} tests in use)\n\n", d.tests_used);
  o += fmt::format("  {:<38} {:>10} {:>16}\n", "", "unweighted", "rate-weighted");
  o += fmt::format("  {:<38} {:>10} {:>16}\n", "fault detection", Percent(d.detection),
                   Percent(d.detection_weighted));
  o += fmt::format("  {:<38} {:>10} {:>16}\n", "expected detection (with pd)", "",
                   Percent(d.detection_expected_weighted));
  for (int k = 0; k < 3; ++k) {
    o += fmt::format("  {:<38} {:>10} {:>16}\n",
                     fmt::format("isolation to {} failure mode{}",
                                 k == 0 ? "1" : fmt::format("<= {}", k + 1), k == 0 ? "" : "s"),
                     Percent(d.isolation_mode[k]), Percent(d.isolation_mode_weighted[k]));
  }
  for (int k = 0; k < 3; ++k) {
    o += fmt::format("  {:<38} {:>10} {:>16}\n",
                     fmt::format("isolation to {} LRU{}",
                                 k == 0 ? "1" : fmt::format("<= {}", k + 1), k == 0 ? "" : "s"),
                     Percent(d.isolation_lru[k]), Percent(d.isolation_lru_weighted[k]));
  }
  std::size_t ambiguous = 0;
  for (const AmbiguityGroup& g : d.groups) ambiguous += g.modes.size() > 1 ? 1 : 0;
  o += fmt::format("\nAmbiguity groups with more than one failure mode ({} of {} groups):\n",
                   ambiguous, d.groups.size());
  std::size_t shown = 0;
  for (const AmbiguityGroup& g : d.groups) {
    if (g.modes.size() < 2) continue;
    if (++shown > 40) continue;
    o += fmt::format("  G{:<4} {} modes, {} LRU{}: {}\n", &g - d.groups.data(), g.modes.size(),
                     g.lru_count, g.lru_count == 1 ? "" : "s",
                     ListOf(
                         g.modes.size(), [&](std::size_t k) { return m.node_id(g.modes[k]); }, 12));
    o += fmt::format("         signature: {}\n",
                     ListOf(
                         g.tests.size(), [&](std::size_t k) { return m.test_id(g.tests[k]); }, 12));
    if (g.split_node >= 0) {
      std::string kind = EnumName(m.kind(g.split_node));  // "failure_mode" -> "failure mode"
      std::replace(kind.begin(), kind.end(), '_', ' ');
      o += fmt::format("         split: a test on {} '{}' separates {} from {}\n", kind,
                       m.node_id(g.split_node), g.split_count,
                       static_cast<int32_t>(g.modes.size()) - g.split_count);
    }
  }
  if (shown > 40) o += fmt::format("  ... ({} more groups)\n", shown - 40);
  o += fmt::format(
      "\nUndetected failure modes ({}): {}\n\n", d.undetected.size(),
      ListOf(d.undetected.size(), [&](std::size_t k) { return m.node_id(d.undetected[k]); }));
}

void CoverageTable(const CompiledModel& m, const CoverageResult& c, std::string& o) {
  o += fmt::format("PROGNOSTIC COVERAGE  (rate-weighted mean {:.3f})\n\n", c.mean_weighted);
  static const char* kAreas[] = {"sc", "fc", "-"};
  static const CoverageCondition kConds[] = {CoverageCondition::kAlarm, CoverageCondition::kWarning,
                                             CoverageCondition::kOk};
  o += "1. By area and condition (sc = safety critical, fc = flight critical):\n";
  o += fmt::format("  {:<6} {:>8} {:>8} {:>8}\n", "area", "alarm", "warning", "ok");
  for (int a = 0; a < 3; ++a) {
    o += fmt::format("  {:<6} {:>8} {:>8} {:>8}\n", kAreas[a], c.counts[a][2], c.counts[a][1],
                     c.counts[a][0]);
  }
  for (int a = 0; a < 3; ++a) {
    for (CoverageCondition cond : kConds) {
      std::vector<int32_t> list;
      for (int32_t i : c.by_coverage) {
        if (c.modes[i].area == kAreas[a] && c.modes[i].condition == cond) list.push_back(i);
      }
      if (list.empty()) continue;
      o += fmt::format("  {} / {:<8} {}\n", kAreas[a], EnumName(cond),
                       ListOf(
                           list.size(), [&](std::size_t k) { return m.node_id(list[k]); }, 15));
    }
  }
  o += "\n2. Sorted by coverage (least covered first):\n";
  o += fmt::format("  {:<34} {:>8} {:>5} {:>7} {:<8} {}\n", "failure mode", "coverage", "area",
                   "region", "cond.", "prognostic algorithms");
  for (std::size_t k = 0; k < std::min(c.by_coverage.size(), std::size_t{60}); ++k) {
    const int32_t i = c.by_coverage[k];
    const ModeCoverage& x = c.modes[i];
    o += fmt::format(
        "  {:<34} {:>8.3f} {:>5} {:>7} {:<8} {}\n", m.node_id(i), x.coverage, x.area,
        EnumName(x.region), EnumName(x.condition),
        ListOf(
            x.algorithms.size(), [&](std::size_t q) { return m.test_id(x.algorithms[q]); }, 4));
  }
  if (c.by_coverage.size() > 60) {
    o += fmt::format("  ... ({} more)\n", c.by_coverage.size() - 60);
  }
  o += "\n3. Criticality matrix with the failure modes in each cell:\n";
  CriticalityResult grid;
  grid.levels = c.levels;
  grid.risk = c.risk;
  grid.cells = c.cells;
  o += CriticalityGrid(grid, &m);
  o += "\n";
}

std::string PointLine(const CompiledModel& m, const char* name, const TradePoint& p) {
  return fmt::format(
      "  {:<10} {:>10.1f} {:>9.2f} {:>9} {:>9} {:>9} {:>9.4f}  {}\n", name, p.cost, p.weight_kg,
      Percent(p.detection), Percent(p.isolation), Percent(p.coverage), p.objective,
      ListOf(
          p.selected.size(), [&](std::size_t k) { return m.test_id(p.selected[k]); }, 10));
}

void TradeTable(const CompiledModel& m, const TradeResult& t, std::string& o) {
  o += fmt::format("TRADE STUDY  ({} method, {} candidates, {} baseline items, {} evaluations)\n\n",
                   EnumName(t.method), t.candidates.size(), t.baseline.size(), t.evaluations);
  o += fmt::format("  {:<10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9}  {}\n", "set", "cost", "kg",
                   "detect", "isolate", "cover", "objective", "chosen (beyond baseline)");
  o += PointLine(m, "baseline", t.none);
  o += PointLine(m, "best", t.best);
  o += PointLine(m, "all", t.all);
  o += "  detect, isolate, cover: of the set's own tests (the baseline items plus the candidates it\n"
       "  chooses); DIAGNOSABILITY above counts every test in the model, so its fault detection\n"
       "  can exceed the baseline's here.\n";
  o += fmt::format("\nPareto front, cost against isolation ({} points{}):\n", t.pareto.size(),
                   t.method == TradeMethod::kGreedy ? ", along the greedy path" : "");
  for (std::size_t k = 0; k < std::min(t.pareto.size(), std::size_t{30}); ++k) {
    o += PointLine(m, fmt::format("P{}", k).c_str(), t.pareto[k]);
  }
  if (t.pareto.size() > 30) o += fmt::format("  ... ({} more)\n", t.pareto.size() - 30);
  o += "\n";
}

}  // namespace

std::string RenderTable(const CompiledModel& m, const DesignReport& r) {
  std::string o;
  o += fmt::format(
      "Model '{}': {} blocks, {} failure modes, {} symptoms, {} effects, {} sensors, "
      "{} algorithms, {} maintenance tasks, {} causal links\n\n",
      m.model.name, m.num_blocks(), m.num_modes, m.num_symptoms, m.num_effects, m.num_sensors,
      m.num_algorithms, m.num_tasks, m.causal_out.cols.size());
  if (r.criticality) CriticalityTable(m, *r.criticality, o);
  if (r.reliability) ReliabilityTable(m, *r.reliability, o);
  if (!r.reachability.empty()) {
    o += "REACHABILITY\n\n";
    for (const ReachabilityResult& x : r.reachability) {
      o += fmt::format("{} '{}'\n", EnumName(x.target_kind), x.target);
      ReachSetTable(m, "at the target", x.at_target, o);
      ReachSetTable(m, "upstream (causes)", x.upstream, o);
      ReachSetTable(m, "downstream (consequences)", x.downstream, o);
      o += "\n";
    }
  }
  if (r.diagnosability) DiagnosabilityTable(m, *r.diagnosability, o);
  if (r.coverage) CoverageTable(m, *r.coverage, o);
  if (r.trade) TradeTable(m, *r.trade, o);
  return o;
}

}  // namespace emaphm::design
