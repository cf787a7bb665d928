#pragma once
// Graphviz layout of a DOT text to SVG in-process, through libgvc (Debian libgraphviz-dev), so
// `design graph -o model.svg` needs no `dot` program.

#include <string>

namespace emaphm::cli {

/// Lays out `dot` with Graphviz's "dot" engine and renders it as SVG. Throws std::runtime_error
/// if Graphviz rejects the text (it is produced by design::ToDot, so that is a bug).
[[nodiscard]] std::string RenderDotToSvg(const std::string& dot);

}  // namespace emaphm::cli
