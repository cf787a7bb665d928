// Graphviz DOT export of the functional model and the failure propagation.
#include <fmt/format.h>

#include <array>

#include "emaphm/design/graph.h"

namespace emaphm::design {

namespace {

std::string DotId(const std::string& prefix, const std::string& id) {
  std::string s = "\"" + prefix;
  for (char c : id) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

std::string DotLabel(const std::string& text) {
  std::string s = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

/// Edge colour of each connection type, in the order of EnumNames(ConnectionType).
const char* ConnectionColor(ConnectionType t) {
  static constexpr std::array<const char*, 5> kColors = {"black", "blue", "cyan4", "darkgreen",
                                                         "red"};
  static_assert(kColors.size() == EnumNames(ConnectionType{}).size());
  return kColors[static_cast<std::size_t>(t)];
}

void BlockCluster(const CompiledModel& m, int32_t b, int depth, std::string& o) {
  const Block& blk = m.model.blocks[b];
  const std::string indent(static_cast<std::size_t>(2 * depth + 2), ' ');
  const std::string label = blk.name + (blk.lru ? " [LRU]" : "");
  if (m.block_children.degree(b) == 0) {
    o += fmt::format("{}{} [label={}, shape=box{}];\n", indent, DotId("b:", blk.id),
                     DotLabel(label), blk.lru ? ", style=bold" : "");
    return;
  }
  o += fmt::format("{}subgraph {} {{\n{}  label={};{}\n", indent, DotId("cluster_", blk.id), indent,
                   DotLabel(label), blk.lru ? " style=bold;" : "");
  o += fmt::format("{}  {} [label={}, shape=box, style=dashed];\n", indent, DotId("b:", blk.id),
                   DotLabel(blk.name));
  for (const int32_t* p = m.block_children.begin(b); p != m.block_children.end(b); ++p) {
    BlockCluster(m, *p, depth + 1, o);
  }
  o += indent + "}\n";
}

}  // namespace

std::string ToDot(const CompiledModel& m, GraphView view) {
  // newrank: rank the whole graph at once, clusters included. Graphviz 2.42 (Debian 12) ranks
  // each cluster on its own by default, and with labelled edges between nested clusters that
  // ranking fails ("trouble in init_rank") and the layout then frees memory twice.
  std::string o = fmt::format("digraph {} {{\n  rankdir=LR;\n  newrank=true;\n  node [fontsize=10];\n",
                              DotLabel(m.model.name.empty() ? "design" : m.model.name));
  if (view != GraphView::kPropagation) {
    o += "  // functional model: blocks (nested), typed connections\n";
    for (int32_t b = 0; b < m.num_blocks(); ++b) {
      if (m.block_parent[b] < 0) BlockCluster(m, b, 0, o);
    }
    for (const Connection& c : m.model.connections) {
      o += fmt::format("  {} -> {} [color={}, label={}];\n", DotId("b:", c.from.id),
                       DotId("b:", c.to.id), ConnectionColor(c.type), DotLabel(EnumName(c.type)));
    }
  }
  if (view != GraphView::kFunctional) {
    o += "  // failure propagation: modes -> symptoms/effects; tests observing them\n";
    for (int32_t v = 0; v < m.num_nodes(); ++v) {
      const char* shape = m.kind(v) == NodeKind::kFailureMode ? "ellipse, color=red"
                          : m.kind(v) == NodeKind::kSymptom   ? "diamond, color=orange"
                                                              : "box, color=purple";
      o += fmt::format("  {} [label={}, shape={}];\n", DotId("n:", m.node_id(v)),
                       DotLabel(m.node_id(v)), shape);
    }
    for (int32_t v = 0; v < m.num_nodes(); ++v) {
      for (const int32_t* p = m.causal_out.begin(v); p != m.causal_out.end(v); ++p) {
        o += fmt::format("  {} -> {};\n", DotId("n:", m.node_id(v)), DotId("n:", m.node_id(*p)));
      }
    }
    for (int32_t t = 0; t < m.num_tests(); ++t) {
      o += fmt::format("  {} [label={}, shape={}];\n", DotId("t:", m.test_id(t)),
                       DotLabel(m.test_id(t)),
                       t < m.num_sensors ? "house, color=darkgreen" : "hexagon, color=blue");
      for (const int32_t* p = m.test_nodes.begin(t); p != m.test_nodes.end(t); ++p) {
        o += fmt::format("  {} -> {} [style=dashed, color=gray40];\n", DotId("n:", m.node_id(*p)),
                         DotId("t:", m.test_id(t)));
      }
    }
  }
  o += "}\n";
  return o;
}

}  // namespace emaphm::design
