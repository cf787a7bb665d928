// Evaluation campaigns: the units' seeds and dispersed values follow the documented draw, the
// per-unit simulation step is the one passed in, totals are the merge of the per-run totals in
// run order, recorded runs follow the simulated ones, and the bundled scenario step runs the
// simulator with the unit's seed and values.
#include "emaphm/workflow/campaign.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/diagnosis/synthetic_plant.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/workflow/campaign_json.h"

namespace emaphm::workflow {
namespace {

namespace dx = emaphm::diagnosis;

const std::string kHealthy =
    std::string(EMAPHM_SOURCE_DIR) + "/examples/diagnosis/scenarios/healthy.yaml";

CampaignOptions Options(int runs) {
  CampaignOptions o;
  o.scenario = kHealthy;
  o.runs = runs;
  o.first_seed = 7;
  o.overrides = {"duration=3"};
  o.dispersions = {{"test.motor.resistance", 0.05}, {"test.bearing.coulomb", 0.1}};
  return o;
}

// A setup whose thresholds nothing healthy exceeds, for the synthetic plant's parameters.
DiagnosisSetup QuietSetup() {
  DiagnosisSetup s;
  s.calibration.model = dx::SyntheticPlantOptions{}.model;
  s.calibration.scales = {0.01, 3.0, 1e-5};
  s.calibration.thresholds.h = {0.05, 0.01, 2e-4, 0.005, 1e9};
  return s;
}

// The synthetic plant as the per-unit step: a winding short of 3 (1 - kappa) = 0.15 from t = 1 s
// in every unit with an odd seed.
TimeSeries SyntheticUnit(const Unit& u) {
  dx::SyntheticPlantOptions o;
  o.duration = 4.0;
  o.seed = u.seed;
  if (u.seed % 2 == 1) o.kappa = [](double t) { return t < 1.0 ? 1.0 : 0.95; };
  return dx::GenerateSyntheticRun(o);
}

TEST(Campaign, UnitsFollowTheDocumentedDraw) {
  const CampaignOptions o = Options(3);
  const std::vector<Unit> units = DrawUnits(o);
  ASSERT_EQ(units.size(), 3u);
  const ema::Scenario nominal = ema::LoadScenarioFile(kHealthy, o.overrides);
  const auto& table = ema::BedParameterTable();
  for (int i = 0; i < 3; ++i) {
    const Unit& u = units[std::size_t(i)];
    EXPECT_EQ(u.index, i);
    EXPECT_EQ(u.seed, 7u + uint64_t(i));
    ASSERT_EQ(u.parameters.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const Dispersion& d = o.dispersions[k];
      EXPECT_EQ(u.parameters[k].first, d.key);
      RandomStream rs(u.seed, "dispersion." + d.key);
      const double p0 = table.Get(nominal.params, table.Find(d.key));
      EXPECT_EQ(u.parameters[k].second, p0 * (1.0 + d.relative_sigma * rs.Normal()));
      EXPECT_NE(u.parameters[k].second, p0);
    }
  }
}

TEST(Campaign, UsesTheGivenStepAndMergesRunsInOrder) {
  const CampaignOptions o = Options(4);
  std::vector<uint64_t> seen;
  const UnitSimulator step = [&](const Unit& u) {
    seen.push_back(u.seed);
    return SyntheticUnit(u);
  };
  int calls = 0;
  const EvaluationSummary s = RunCampaign(
      o, QuietSetup(),
      [&](const Progress& p) {
        ++calls;
        EXPECT_EQ(p.stage, "simulated");
        EXPECT_EQ(p.done, calls);
        EXPECT_EQ(p.total, 4);
      },
      step);
  EXPECT_EQ(seen, (std::vector<uint64_t>{7, 8, 9, 10}));
  EXPECT_EQ(calls, 4);
  ASSERT_EQ(s.units.size(), 4u);
  dx::EvaluationTotals merged;
  for (const UnitResult& u : s.units) merged.Merge(u.totals);
  EXPECT_EQ(s.totals.runs, 4);
  EXPECT_DOUBLE_EQ(s.totals.seconds, 4 * 4.0);
  EXPECT_EQ(s.totals.onsets, merged.onsets);
  EXPECT_EQ(s.totals.confusion, merged.confusion);
  // Seeds 7 and 9 carry the short: one onset each, detected; 8 and 10 stay quiet.
  EXPECT_EQ(s.totals.onsets[dx::kModeWindingShort], 2);
  EXPECT_EQ(s.totals.missed[dx::kModeWindingShort], 0);
  EXPECT_GE(s.units[0].detections, 1);
  EXPECT_EQ(s.units[1].detections, 0);
  EXPECT_GE(s.units[2].detections, 1);
  EXPECT_EQ(s.units[3].detections, 0);
  const nlohmann::json j = EvaluationSummaryToJson(s, dx::EvaluationOptions{});
  ASSERT_EQ(j["runs_detail"].size(), 4u);
  EXPECT_EQ(j["runs_detail"][1]["seed"], 8);
  EXPECT_EQ(j["runs_detail"][1]["detections"], 0);
  EXPECT_EQ(j["runs_detail"][1]["dispersion"]["test.motor.resistance"],
            s.units[1].unit.parameters[0].second);
  EXPECT_EQ(j["runs"], 4);
  // A drawn duty cycle's run also carries its own severity errors and isolated modes (the
  // per-run evaluation of its totals), beside what replays it.
  EvaluationSummary drawn = s;
  drawn.units[0].unit.duty_cycle.description = "sine 20 mm 0.5 Hz";
  const nlohmann::json jd = EvaluationSummaryToJson(drawn, dx::EvaluationOptions{});
  const nlohmann::json own = dx::EvaluationToJson(s.units[0].totals, dx::EvaluationOptions{});
  EXPECT_EQ(jd["runs_detail"][0]["severity"], own["severity"]);
  EXPECT_EQ(jd["runs_detail"][0]["runs_isolated"], own["runs_isolated"]);
  EXPECT_EQ(jd["runs_detail"][0]["runs_isolated"]["winding_short"]["runs"], 1);
  EXPECT_FALSE(jd["runs_detail"][1].contains("severity"));  // not drawn: seed and dispersion
}

// Threads: the units are taken in any order, but the report is the same bytes as on one thread,
// the progress counts up one call at a time, and of two failing units the lower index is
// reported whatever finished first.
TEST(Campaign, ThreadsGiveTheSameBytes) {
  CampaignOptions o = Options(7);
  const std::string one =
      EvaluationSummaryToJson(RunCampaign(o, QuietSetup(), {}, SyntheticUnit),
                              dx::EvaluationOptions{})
          .dump();
  o.threads = 3;
  std::vector<int> done;
  const std::string three =
      EvaluationSummaryToJson(
          RunCampaign(o, QuietSetup(), [&](const Progress& p) { done.push_back(p.done); },
                      SyntheticUnit),
          dx::EvaluationOptions{})
          .dump();
  EXPECT_EQ(one, three);
  EXPECT_EQ(done, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  const UnitSimulator failing = [](const Unit& u) {
    if (u.seed == 12) throw std::runtime_error("seed 12 failed");
    if (u.seed == 9) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the later failure first
      throw std::runtime_error("seed 9 failed");
    }
    return SyntheticUnit(u);
  };
  try {
    (void)RunCampaign(o, QuietSetup(), {}, failing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "seed 9 failed");
  }
  o.threads = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "campaign: threads must be in [1, 1024]");
}

TEST(Campaign, RecordedRunsFollowTheSimulatedOnes) {
  EvaluationPlan plan;
  plan.campaign = Options(1);
  plan.recorded = {"a", "b"};
  std::vector<std::string> loaded;
  const RecordedRunLoader load = [&](const std::string& name) {
    loaded.push_back(name);
    RecordedRun r;
    r.series = SyntheticUnit(Unit{0, name == "a" ? 1u : 2u, {}, {}});
    r.samples = dx::ExtractSamples(r.series, dx::SignalNames{}, {});
    return r;
  };
  const EvaluationSummary s = Evaluate(plan, QuietSetup(), load, {}, SyntheticUnit);
  EXPECT_EQ(loaded, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(s.recorded.size(), 2u);
  EXPECT_EQ(s.recorded[0].name, "a");
  EXPECT_EQ(s.totals.runs, 3);
  // Unit seed 7 and recorded "a" (seed 1) carry the short.
  EXPECT_EQ(s.totals.onsets[dx::kModeWindingShort], 2);
  const nlohmann::json j = EvaluationSummaryToJson(s, dx::EvaluationOptions{});
  ASSERT_EQ(j["runs_detail"].size(), 3u);
  EXPECT_EQ(j["runs_detail"][1]["file"], "a");
  EXPECT_EQ(j["runs_detail"][2]["file"], "b");
  EvaluationPlan empty;
  std::string why;
  EXPECT_FALSE(empty.IsValid(&why));
  EXPECT_FALSE(empty.IsValid(nullptr));
  EXPECT_THROW((void)Evaluate(empty, QuietSetup(), load), InputError);
}

TEST(Campaign, ScenarioStepSimulatesTheUnit) {
  CampaignOptions o = Options(1);
  const UnitSimulator step = ScenarioFileSimulator(o);
  const Unit u = DrawUnits(o)[0];
  const TimeSeries a = step(u), b = step(u);
  EXPECT_EQ(a.metadata().at("seed"), "7");
  EXPECT_NEAR(a.time().back(), 3.0, 1e-9);
  ASSERT_NE(a.Find("test.sensor.bus_current"), nullptr);
  EXPECT_EQ(a.Find("test.sensor.bus_current")->values, b.Find("test.sensor.bus_current")->values);
}

TEST(Campaign, DispersionSpecsAreChecked) {
  const auto d = ParseDispersions({"test.motor.resistance=0.05"});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "test.motor.resistance");
  EXPECT_EQ(d[0].relative_sigma, 0.05);
  EXPECT_THROW((void)ParseDispersions({"test.motor.resistance"}), InputError);
  EXPECT_THROW((void)ParseDispersions({"test.motor.resistance=0.05x"}), InputError);
  EXPECT_THROW((void)ParseDispersions({"test.motor.resistance=0.5"}), InputError);
  EXPECT_THROW((void)ParseDispersions({"test.motor.resistanse=0.05"}), InputError);
  CampaignOptions o = Options(1);
  EXPECT_TRUE(o.IsValid(nullptr));
  o.dispersions[0].key = "test.motor.torque_constant_ratio";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("unknown parameter"), std::string::npos);
}

// The window estimator's unknowns are lumped quantities of the reduced model in their own
// namespace, never names of the simulator's parameter table (issue 10).
TEST(Campaign, EstimatedQuantitiesAreNotSimulatorParameters) {
  const auto& table = ema::BedParameterTable();
  for (int p = 0; p < dx::kNumParams; ++p) {
    const std::string name = dx::ParamName(p);
    EXPECT_EQ(name.rfind("diag.estimate.", 0), 0u) << name;
    EXPECT_LT(table.Find(name), 0) << name;
  }
}

}  // namespace
}  // namespace emaphm::workflow
