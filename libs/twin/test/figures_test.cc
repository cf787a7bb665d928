#include "emaphm/twin/figures.h"

#include <gtest/gtest.h>

namespace emaphm::twin {
namespace {

validation::RigCycle Ramp(double offset) {
  validation::RigCycle c;
  for (int k = 0; k < 5; ++k) {
    c.time.push_back(0.5 * k);
    c.set_point.push_back(0.01 * k);
    c.position.push_back(0.01 * k - 1e-3 * offset);
    c.current.push_back(0.4 + 0.1 * k + offset);
  }
  return c;
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(Figures, OverlayDrawsEveryRecordedCycleAndTheTwinInBothPanels) {
  const auto a = Ramp(0.0), b = Ramp(0.2), twin = Ramp(0.1);
  const std::string svg = OverlaySvg({"normal at 20 kgf", {&a, &b}, &twin});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("normal at 20 kgf"), std::string::npos);
  EXPECT_EQ(Count(svg, "<polyline"), 6u);          // (2 recorded + twin) x 2 panels
  EXPECT_EQ(Count(svg, "stroke=\"#c0392b\""), 2u);  // the twin, once per panel
  // Axis range of the position panel spans the traces: 0 .. 0.2 mm, padded by 5 %.
  EXPECT_NE(svg.find(">-0.01<"), std::string::npos) << svg.substr(0, 600);
  EXPECT_NE(svg.find(">0.21<"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::twin
