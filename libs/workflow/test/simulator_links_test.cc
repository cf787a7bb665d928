// Checked links: a simulator link is accepted only for a target the simulator lists, with a
// kind that target takes and a severity range that keeps the faulted parameter valid; the
// diagnosis-output link names real outputs, failure modes and algorithms.
#include "emaphm/workflow/simulator_links.h"

#include <gtest/gtest.h>

#include <string>

#include "emaphm/core/error.h"

namespace emaphm::workflow {
namespace {

design::SimulatorLink Link(std::string target, std::string kind, double lo, double hi) {
  design::SimulatorLink l;
  l.target = std::move(target);
  l.kind = std::move(kind);
  l.severity_min = lo;
  l.severity_max = hi;
  l.mark = {"m.yaml", 10, 5};
  l.target_mark = {"m.yaml", 10, 20};
  l.severity_mark = {"m.yaml", 10, 60};
  l.key = "failure_modes[3].simulator";
  return l;
}

std::string ErrorOf(const design::SimulatorLink& l) {
  try {
    (void)CheckSimulatorLink(l);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimulatorLinks, AcceptsTheBundledKindsOfTarget) {
  EXPECT_EQ(CheckSimulatorLink(Link("test.motor.phase_a.turns_fraction", "gain", 0.7, 0.98)),
            sim::FaultKind::kGain);
  EXPECT_EQ(CheckSimulatorLink(Link("test.bearing.friction", "offset", 0.02, 0.3)),
            sim::FaultKind::kOffset);
  EXPECT_EQ(CheckSimulatorLink(Link("test.sensor.ram_position", "stuck", 0, 0)),
            sim::FaultKind::kStuck);
}

TEST(SimulatorLinks, UnknownTargetNamesPositionAndSuggestion) {
  const std::string e = ErrorOf(Link("test.screw.jamforce", "offset", 5000, 50000));
  EXPECT_NE(e.find("m.yaml:10:20"), std::string::npos) << e;
  EXPECT_NE(e.find("failure_modes[3].simulator.target"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'test.screw.jam_force'"), std::string::npos) << e;
}

TEST(SimulatorLinks, KindMustSuitTheTarget) {
  // bias is a signal fault; a parameter takes gain or offset only.
  const std::string e = ErrorOf(Link("test.bearing.friction", "bias", 0.0, 0.1));
  EXPECT_NE(e.find("does not apply to parameter"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(Link("test.sensor.ram_position", "offset", 0, 1)).find("signal"),
            std::string::npos);
}

TEST(SimulatorLinks, SeverityOutsideTheValidRange) {
  // turns_fraction nominal 1, valid (0, 1]: gain 1.2 gives 1.2, outside.
  const std::string e = ErrorOf(Link("test.motor.phase_a.turns_fraction", "gain", 0.7, 1.2));
  EXPECT_NE(e.find("m.yaml:10:60"), std::string::npos) << e;
  EXPECT_NE(e.find("severity 1.2"), std::string::npos) << e;
  // friction nominal 0, valid [0, 1]: offset 1.5 gives 1.5; offset -0.1 gives -0.1.
  EXPECT_FALSE(ErrorOf(Link("test.bearing.friction", "offset", 0.0, 1.5)).empty());
  EXPECT_FALSE(ErrorOf(Link("test.bearing.friction", "offset", -0.1, 0.2)).empty());
  EXPECT_FALSE(ErrorOf(Link("test.sensor.ram_position", "noise", -1e-3, 1e-3)).empty());
}

TEST(SimulatorLinks, CheckModelCollectsEveryProblemInFileOrder) {
  design::Model m;
  design::FailureMode a, b, c;
  a.id = "a";
  a.simulator = Link("test.nope", "gain", 1, 1);
  a.simulator->target_mark.line = 30;
  b.id = "b";
  b.simulator = Link("test.bearing.friction", "offset", 0.0, 0.1);
  c.id = "c";
  c.simulator = Link("test.motor.flux_fraction", "gain", 0.5, 2.0);
  c.simulator->severity_mark.line = 12;
  m.failure_modes = {a, b, c};
  design::Problems p;
  CheckSimulatorLinks(m, &p);
  ASSERT_EQ(p.errors.size(), 2u);
  EXPECT_EQ(p.errors[0].mark().line, 12);
  EXPECT_EQ(p.errors[1].mark().line, 30);
}

design::Model SmallModel() {
  design::Model m;
  design::FailureMode f;
  f.id = "motor.winding_short";
  m.failure_modes.push_back(f);
  f.id = "motor.bearing_wear";
  m.failure_modes.push_back(f);
  design::Algorithm a;
  a.id = "diag.winding_estimator";
  m.algorithms.push_back(a);
  return m;
}

std::string OutputError(const std::string& yaml) {
  try {
    (void)ParseDiagnosisOutputLinks(yaml::Node::LoadString(yaml, "c.yaml"), SmallModel());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DiagnosisOutputLinks, ParsesAndFinds) {
  const auto links = ParseDiagnosisOutputLinks(
      yaml::Node::LoadString("winding_short: {failure_modes: [motor.winding_short], algorithm: "
                             "diag.winding_estimator, severity: {scale: -1, offset: 1}}\n"
                             "unknown: {}\n",
                             "c.yaml"),
      SmallModel());
  ASSERT_EQ(links.size(), 2u);
  const DiagnosisOutputLink* l = FindOutputFor(links, "motor.winding_short");
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->output, "winding_short");
  EXPECT_EQ(l->algorithm, "diag.winding_estimator");
  EXPECT_DOUBLE_EQ(l->severity(0.8), 0.2);  // 1 - n
  EXPECT_EQ(FindOutputFor(links, "motor.bearing_wear"), nullptr);
}

TEST(DiagnosisOutputLinks, BadEntriesAreInputErrors) {
  EXPECT_NE(OutputError("winding_shrt: {}\n").find("did you mean 'winding_short'"),
            std::string::npos);
  const std::string e = OutputError("bearing_wear: {failure_modes: [motor.bearing_waer]}\n");
  EXPECT_NE(e.find("c.yaml:1:32"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'motor.bearing_wear'"), std::string::npos) << e;
  EXPECT_NE(OutputError("winding_short: {algorithm: diag.nothing}\n").find("no algorithm"),
            std::string::npos);
  EXPECT_NE(OutputError("winding_short: {failure_modes: [motor.winding_short]}\n"
                        "unknown: {failure_modes: [motor.winding_short]}\n")
                .find("already isolated"),
            std::string::npos);
  EXPECT_NE(OutputError("winding_short: {detects: []}\n").find("detects"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::workflow
