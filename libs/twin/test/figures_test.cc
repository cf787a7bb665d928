#include "emaphm/twin/figures.h"

#include <gtest/gtest.h>

#include "emaphm/twin/figures_json.h"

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
  const std::string svg = OverlaySvg({"normal at 20 kgf", "normal", {&a, &b}, &twin});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("normal at 20 kgf"), std::string::npos);
  EXPECT_EQ(Count(svg, "<polyline"), 6u);          // (2 recorded + twin) x 2 panels
  EXPECT_EQ(Count(svg, "stroke=\"#c0392b\""), 2u);  // the twin, once per panel
  // Axis range of the position panel spans the traces: 0 .. 0.2 mm, padded by 5 %.
  EXPECT_NE(svg.find(">-0.01<"), std::string::npos) << svg.substr(0, 600);
  EXPECT_NE(svg.find(">0.21<"), std::string::npos);
}

TEST(Figures, OverlayJsonHoldsEveryCycleAsPositionErrorAndCurrentInSiUnits) {
  auto a = Ramp(0.0), b = Ramp(0.2), twin = Ramp(0.1);
  a.run = 3;
  a.cycle = 17;
  a.source = "normal.csv";
  a.first_line = 42;
  const nlohmann::json j =
      OverlayJson({{"t", "normal", {&a, &b}, &twin}}, {"rig.yaml", "data", 196.133});
  EXPECT_EQ(j["schema"], "emaphm.twin.overlay/1");
  EXPECT_EQ(j["units"]["position_error"], "m");
  EXPECT_DOUBLE_EQ(j["load_kgf"].get<double>(), 20.0);  // 196.133 N / 9.80665, to 6 digits
  ASSERT_EQ(j["conditions"].size(), 1u);
  const auto& c = j["conditions"][0];
  EXPECT_EQ(c["condition"], "normal");
  EXPECT_EQ(c["time_s"], nlohmann::json({0.0, 0.5, 1.0, 1.5, 2.0}));
  ASSERT_EQ(c["recorded"].size(), 2u);
  EXPECT_EQ(c["recorded"][0]["run"], 3);
  EXPECT_EQ(c["recorded"][0]["cycle"], 17);
  EXPECT_EQ(c["recorded"][0]["first_line"], 42);
  // e = set point - position = 1e-3 offset m, rounded to 6 digits: 0.0002 exactly as text.
  EXPECT_EQ(c["recorded"][1]["position_error_m"][3].dump(), "0.0002");
  EXPECT_DOUBLE_EQ(c["recorded"][1]["current_A"][2].get<double>(), 0.8);  // 0.4 + 0.2 + 0.2
  EXPECT_DOUBLE_EQ(c["twin"]["position_error_m"][4].get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(c["twin"]["current_A"][0].get<double>(), 0.5);
}

}  // namespace
}  // namespace emaphm::twin
