// The run-to-failure segment scheme against closed forms, the carried thermal network against
// its steady state, mission summaries against hand-worked numbers, and scenario-file errors.
#include "emaphm/workflow/run_to_failure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../src/run_to_failure_internal.h"
#include "emaphm/core/error.h"
#include "emaphm/core/random.h"

namespace emaphm::workflow {
namespace {

namespace dg = emaphm::degradation;

// Constant AF over 40 segments of 600 s: the segment scheme is Advance over 24,000 s, and both
// match the closed form. L_ref = 1000 s, AF = 2 (T = T_ref + HIC), m_L = 1.5: D = 1.5 * 2 t /
// 1000, initiation at t_i = 1000 / 3 s; then s = s_0 exp(m_g r AF (t - t_i)).
TEST(RunToFailureSegments, InsulationUnderConstantTemperatureIsTheClosedForm) {
  dg::ProgressionModel m = dg::DefaultProgression(dg::Mechanism::kInsulation);
  m.insulation.reference_life = 1000.0;
  m.insulation.growth_rate = 1.0e-4;
  const double af = dg::ThermalAcceleration(
      m.insulation, m.insulation.reference_temperature + m.insulation.halving_interval);
  ASSERT_NEAR(af, 2.0, 1e-12);
  const dg::Stress stress{af, 0.0};
  const double scales[2] = {1.5, 0.8};
  dg::ProgressionState seg = dg::StateFromSeverity(m, 0.0, 0.0);
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE(std::isinf(AdvanceSegment(m, stress, 600.0, scales, 0.99, &seg)));
  }
  dg::ProgressionState whole = dg::StateFromSeverity(m, 0.0, 0.0);
  dg::Advance(m, stress, 24000.0, scales, &whole);
  const double t_i = 1000.0 / 3.0;
  const double s = 0.02 * std::exp(0.8 * 1.0e-4 * 2.0 * (24000.0 - t_i));
  EXPECT_NEAR(dg::Severity(m, seg), s, 1e-12 * s);
  EXPECT_NEAR(dg::Severity(m, whole), s, 1e-12 * s);
  EXPECT_NEAR(seg.x[0], 1.5 * 2.0 * 24000.0 / 1000.0, 1e-9);
}

// Archard with feedback at constant power: V(t) = V_c (exp(a t / V_c) - 1), x = c V. The exact
// crossing inside a segment is t* = (V_c / a) ln(1 + x_EoL / x_c), and the state there has the
// threshold severity.
TEST(RunToFailureSegments, WearCrossingInsideASegmentIsExact) {
  const dg::ProgressionModel m = dg::DefaultProgression(dg::Mechanism::kBearingWear);
  const dg::WearParams& w = m.wear;
  const double power = 60.0, scale = 2.0, threshold = 0.1;
  const double a = scale * w.wear_coefficient * w.sliding_ratio * power / w.hardness;
  const double vc = w.feedback_severity / w.severity_per_volume;
  const double t_star = vc / a * std::log(1.0 + threshold / w.feedback_severity);
  const double segment = t_star / 7.3;  // crossing inside the 8th segment
  dg::ProgressionState s = dg::StateFromSeverity(m, 0.0, 0.0);
  double t = 0.0, crossing = 0.0;
  for (int k = 0; k < 10; ++k) {
    crossing = AdvanceSegment(m, {1.0, power}, segment, &scale, threshold, &s);
    if (std::isfinite(crossing)) break;
    t += segment;
  }
  ASSERT_TRUE(std::isfinite(crossing));
  EXPECT_NEAR(t + crossing, t_star, 1e-9 * t_star);
  EXPECT_NEAR(dg::Severity(m, s), threshold, 1e-12);
  EXPECT_EQ(static_cast<int>(t / segment), 7);
}

ThermalSetting LinearNetwork() {
  ThermalSetting th;
  th.params.emissivity = 0.0;  // linear: steady T_w = T_a + q (R_ws + 1 / (h A))
  th.ambient = 300.0;
  th.temperature_coefficient = 0.0;
  return th;
}

MissionRun ConstantHeatMission(double heat, double power) {
  MissionRun m;
  m.duration = 10.0;
  m.step = 0.1;
  m.heat.assign(100, heat);
  m.winding_temperature.assign(100, 300.0);
  m.ram_power = power;
  return m;
}

// 20 W into the default network without radiation: R_ws = 0.3 K/W, h A = 0.6 W/K, so the steady
// winding temperature is 300 + 20 (0.3 + 1 / 0.6) = 339.33 K; the surface time constant is
// about C_s / (h A) = 3000 s, so 60,000 s is steady to e^-20.
TEST(RunToFailureThermal, CarriedNetworkReachesTheSteadyState) {
  const ThermalSetting th = LinearNetwork();
  const dg::ProgressionModel bearing = dg::DefaultProgression(dg::Mechanism::kBearingWear);
  ThermalState state{300.0, 300.0, 300.0};
  const dg::Stress s = CarryThermal(ConstantHeatMission(20.0, 42.0), th, 60000.0, bearing, &state);
  EXPECT_NEAR(state.winding, 300.0 + 20.0 * (0.3 + 1.0 / 0.6), 1e-6);
  EXPECT_NEAR(state.surface, 300.0 + 20.0 / 0.6, 1e-6);
  EXPECT_DOUBLE_EQ(s.ram_power, 42.0);
}

// Carrying the state over: two segments of 600 s end where one of 1200 s does, and the mean AF
// of the two is the mean of the one.
TEST(RunToFailureThermal, StateCarriesOverBetweenSegments) {
  const ThermalSetting th = LinearNetwork();
  const dg::ProgressionModel ins = dg::DefaultProgression(dg::Mechanism::kInsulation);
  const MissionRun mission = ConstantHeatMission(30.0, 0.0);
  ThermalState a{300.0, 300.0, 300.0}, b = a;
  const dg::Stress s1 = CarryThermal(mission, th, 600.0, ins, &a);
  const dg::Stress s2 = CarryThermal(mission, th, 600.0, ins, &a);
  const dg::Stress whole = CarryThermal(mission, th, 1200.0, ins, &b);
  EXPECT_NEAR(a.winding, b.winding, 1e-9);
  EXPECT_NEAR(a.surface, b.surface, 1e-9);
  EXPECT_NEAR(0.5 * (s1.thermal_acceleration + s2.thermal_acceleration), whole.thermal_acceleration,
              1e-12 * whole.thermal_acceleration);
  EXPECT_GT(s2.thermal_acceleration, s1.thermal_acceleration);  // the winding keeps heating
  // Without heat the winding stays at ambient: <AF> = AF(300 K) exactly.
  ThermalState cold{300.0, 300.0, 300.0};
  const dg::Stress s0 = CarryThermal(ConstantHeatMission(0.0, 0.0), th, 600.0, ins, &cold);
  EXPECT_NEAR(s0.thermal_acceleration, dg::ThermalAcceleration(ins.insulation, 300.0),
              1e-12 * s0.thermal_acceleration);
}

// The copper loss follows the carried temperature: a bin simulated at 300 K with 10 W gives
// 10 (1 + a (T - T_ref)) / (1 + a (300 - T_ref)) W at T; a = 0.004 /K, T_ref = 300 K, T = 350 K:
// 12 W. With C_w = 1e6 J/K and T_w = T_s, one second raises T_w by 12e-6 K.
TEST(RunToFailureThermal, CopperLossFollowsTheCarriedTemperature) {
  ThermalSetting th = LinearNetwork();
  th.temperature_coefficient = 0.004;
  th.reference_temperature = 300.0;
  th.params.winding_capacitance = 1.0e6;
  th.params.surface_capacitance = 1.0e6;
  const dg::ProgressionModel bearing = dg::DefaultProgression(dg::Mechanism::kBearingWear);
  ThermalState state{350.0, 350.0, 350.0};
  (void)CarryThermal(ConstantHeatMission(10.0, 0.0), th, 1.0, bearing, &state);
  EXPECT_NEAR((state.winding - 350.0) * 1.0e6, 12.0, 1e-3);
}

// E_cu = 10 t J, F = 1000 N, v = 0.01 sin-free constant: heat 10 W in every bin, P = 10 W.
// Thermal memory of the future use: missions A (mean 1) and B (mean 3) drawn independently
// with probability 1/2 (d_k = -1 or +1), and each segment warmed by the one before it,
// e_k = c d_{k-1}. Then gamma_0^ee = c^2, gamma_1^de = c, and every other term has zero
// expectation: the variance rate added is tau (c^2 + 2 c) = 1.25 tau for c = 0.5, within the
// sampling error of 20,000 segments (about 0.03). Without memory (e = 0) it is exactly zero.
TEST(RunToFailureUsage, ThermalMemoryVarianceRateOfAnAutoregressiveSequence) {
  const std::vector<RtfMission> missions = {{"A", 0.5, {}}, {"B", 0.5, {}}};
  const std::vector<double> mean = {1.0, 3.0};
  RandomStream rng(3, "memory");
  std::vector<std::size_t> drawn;
  std::vector<double> stress, plain;
  double previous = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const std::size_t j = rng.Uniform() < 0.5 ? 0 : 1;
    drawn.push_back(j);
    stress.push_back(mean[j] + 0.5 * previous);
    plain.push_back(mean[j]);
    previous = mean[j] - 2.0;
  }
  EXPECT_NEAR(ThermalMemoryVarianceRate(missions, drawn, stress, mean, 1200.0) / 1200.0, 1.25,
              0.05);
  EXPECT_EQ(ThermalMemoryVarianceRate(missions, drawn, plain, mean, 1200.0), 0.0);
}

TEST(RunToFailureMission, SummaryOfAHandMadeRun) {
  TimeSeries ts;
  for (int i = 0; i <= 200; ++i) ts.time().push_back(0.01 * i);
  auto add = [&](const char* name, auto f) {
    Channel c;
    c.name = name;
    for (double t : ts.time()) c.values.push_back(f(t));
    ts.channels().push_back(c);
  };
  add("test.energy.copper", [](double t) { return 10.0 * t; });
  add("test.motor.winding_temperature", [](double t) { return 300.0 + t; });
  add("bed.load_cell.force", [](double) { return -1000.0; });
  add("test.ram.velocity", [](double t) { return t < 1.0 ? 0.01 : -0.01; });
  const MissionRun m = SummariseMission(ts, 0.1, 0.0, "hand-made");
  EXPECT_DOUBLE_EQ(m.duration, 2.0);
  ASSERT_EQ(m.heat.size(), 20u);
  for (double q : m.heat) EXPECT_NEAR(q, 10.0, 1e-9);
  EXPECT_NEAR(m.winding_temperature[3], 300.35, 1e-9);
  EXPECT_NEAR(m.ram_power, 10.0, 1e-9);
  // Settled after 0.5 s: 1.5 s left, 15 bins, the first centred at 0.55 s.
  const MissionRun settled = SummariseMission(ts, 0.1, 0.5, "hand-made");
  EXPECT_DOUBLE_EQ(settled.duration, 1.5);
  ASSERT_EQ(settled.heat.size(), 15u);
  EXPECT_NEAR(settled.winding_temperature[0], 300.55, 1e-9);
  EXPECT_NEAR(settled.ram_power, 10.0, 1e-9);
  EXPECT_THROW((void)SummariseMission(ts, 0.1, 2.0, "hand-made"), InputError);
  ts.channels().pop_back();
  EXPECT_THROW((void)SummariseMission(ts, 0.1, 0.0, "hand-made"), InputError);
}

class RunToFailureFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const auto dir = std::filesystem::path(EMAPHM_SOURCE_DIR) / "examples" / "prognostics";
    path_ = (std::filesystem::temp_directory_path() /
             ("rtf_test_" + std::to_string(::getpid()) + ".yaml"))
                .string();
    std::string t = text;
    for (std::size_t p; (p = t.find("@DIR@")) != std::string::npos;) {
      t.replace(p, 5, dir.string());
    }
    std::ofstream(path_) << t;
    return path_;
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

constexpr const char* kGood = R"(duty: {scenario: @DIR@/rtf/duty.yaml, segment_time: 600}
missions:
  - {name: a, fraction: 0.25}
  - {name: b, fraction: 0.75, set: ["profiles.load.final=7000"]}
health_check:
  scenario: @DIR@/rtf/health-check.yaml
  diagnosis: @DIR@/../diagnosis/landing-gear.yaml
  interval: 1800
end_of_life: {severity: 0.1, tracking_tolerance: 0.002}
)";

TEST_F(RunToFailureFile, ReadsTheKeys) {
  const RtfScenario s = LoadRunToFailureScenario(Write(kGood));
  ASSERT_EQ(s.missions.size(), 2u);
  EXPECT_EQ(s.missions[1].overrides.at(0), "profiles.load.final=7000");
  EXPECT_DOUBLE_EQ(s.check_interval, 1800.0);
  EXPECT_DOUBLE_EQ(s.end_of_life.tracking_tolerance, 0.002);
  EXPECT_TRUE(std::isnan(s.end_of_life.current_limit_fraction));
  EXPECT_TRUE(s.expected_usage_from_missions);
}

void ExpectError(const std::string& path, const std::string& where, const std::string& what) {
  try {
    (void)LoadRunToFailureScenario(path);
    FAIL() << "no error for " << what;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":" + where), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST_F(RunToFailureFile, BadInputNamesFileLineColumnAndKey) {
  std::string t = kGood;
  ExpectError(Write(t.replace(t.find("fraction: 0.25"), 14, "fraction: 0.20")), "3:3",
              "sum to 0.95");
  t = kGood;
  ExpectError(Write(t.replace(t.find("interval: 1800"), 14, "interval: 1000")),
              "8:", "multiple of duty.segment_time");
  t = kGood;
  ExpectError(Write(t.replace(t.find("severity: 0.1"), 13, "severity: -1.")),
              "9:", "end_of_life.severity");
  t = kGood;
  ExpectError(Write(t.replace(t.find("rtf/duty.yaml"), 13, "rtf/nope.yaml")), "1:", "no such file");
  t = kGood;
  ExpectError(Write(t + "seeds: 3\n"), "10:1: 'seeds'", "did you mean 'seed'?");
}

}  // namespace
}  // namespace emaphm::workflow
