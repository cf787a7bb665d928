#include "graph_svg.h"

#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <memory>
#include <stdexcept>

namespace emaphm::cli {

std::string RenderDotToSvg(const std::string& dot) {
  std::unique_ptr<GVC_t, int (*)(GVC_t*)> gvc(gvContext(), gvFreeContext);
  if (!gvc) throw std::runtime_error("Graphviz: cannot create a context");
  std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> g(agmemread(dot.c_str()), agclose);
  if (!g) throw std::runtime_error("Graphviz: cannot parse the DOT text");
  if (gvLayout(gvc.get(), g.get(), "dot") != 0) {
    throw std::runtime_error("Graphviz: layout failed");
  }
  char* data = nullptr;
  unsigned int length = 0;
  const int rc = gvRenderData(gvc.get(), g.get(), "svg", &data, &length);
  gvFreeLayout(gvc.get(), g.get());
  if (rc != 0 || data == nullptr) {
    if (data != nullptr) gvFreeRenderData(data);
    throw std::runtime_error("Graphviz: SVG rendering failed");
  }
  std::string svg(data, length);
  gvFreeRenderData(data);
  return svg;
}

}  // namespace emaphm::cli
