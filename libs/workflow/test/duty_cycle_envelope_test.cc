// Duty cycles drawn from the operating envelope: every draw loads as a scenario, respects the
// ranges and the velocity limit (checked on the parsed profile's analytic rate), is a function
// of the seed alone, and differs between seeds; bad envelope files name file and key.
#include "emaphm/workflow/duty_cycle_envelope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/workflow/campaign.h"

namespace emaphm::workflow {
namespace {

const std::string kHealthy =
    std::string(EMAPHM_SOURCE_DIR) + "/examples/diagnosis/scenarios/healthy.yaml";
const std::string kEnvelope = std::string(EMAPHM_SOURCE_DIR) + "/examples/diagnosis/envelope.yaml";

TEST(DutyCycleEnvelope, DrawsLoadAndStayWithinTheEnvelope) {
  const DutyCycleEnvelope e = LoadDutyCycleEnvelope(kEnvelope);
  const double duration = 20.0;
  std::set<std::string> shapes;
  for (uint64_t seed = 1000; seed < 1040; ++seed) {
    const DrawnDutyCycle d = DrawDutyCycle(e, seed, duration);
    std::vector<std::string> sets = d.overrides;
    sets.push_back("duration=20");
    const ema::Scenario s = ema::LoadScenarioFile(kHealthy, sets);
    const sim::Profile& x = s.bed.command;
    const sim::Profile& f = s.bed.load_profile;
    shapes.insert(std::string(EnumName(x.type)));
    double vmax = 0.0, lo = 1e9, hi = -1e9;
    for (double t = 0.0; t <= duration; t += 1e-3) {
      vmax = std::max(vmax, std::abs(x.Rate(t)));
      lo = std::min(lo, x.Value(t));
      hi = std::max(hi, x.Value(t));
    }
    EXPECT_LE(vmax, e.max_velocity * (1.0 + 1e-9)) << d.description;
    // The motion reaches offset +- A with A in the amplitude range (a chirp or sine may not
    // reach -A within the first millisecond grid: one-sided check on the upper end).
    EXPECT_GE(hi - e.offset, e.amplitude[0] * 0.999) << d.description;
    EXPECT_LE(hi - e.offset, e.amplitude[1] * 1.001) << d.description;
    EXPECT_GE(e.offset - lo, 0.0);
    ASSERT_EQ(f.type, sim::Profile::Type::kRectangular);
    EXPECT_GE(f.low, e.load_low[0]);
    EXPECT_LE(f.low, e.load_low[1]);
    EXPECT_GE(f.high - f.low, e.load_rise[0]);
    EXPECT_LE(f.high - f.low, e.load_rise[1]);
    EXPECT_GE(f.period, e.load_period[0]);
    EXPECT_LE(f.period, e.load_period[1]);
    EXPECT_GE(f.duty, e.load_duty[0]);
    EXPECT_LE(f.duty, e.load_duty[1]);
    EXPECT_GE(s.params.ambient_temperature, e.ambient[0]);
    EXPECT_LE(s.params.ambient_temperature, e.ambient[1]);
  }
  EXPECT_EQ(shapes, (std::set<std::string>{"sine", "chirp", "table"}));
}

TEST(DutyCycleEnvelope, DrawIsAFunctionOfTheSeed) {
  const DutyCycleEnvelope e = LoadDutyCycleEnvelope(kEnvelope);
  EXPECT_EQ(DrawDutyCycle(e, 5, 60.0).overrides, DrawDutyCycle(e, 5, 60.0).overrides);
  EXPECT_NE(DrawDutyCycle(e, 5, 60.0).overrides, DrawDutyCycle(e, 6, 60.0).overrides);
  // The units of a campaign carry the draw of their seed.
  CampaignOptions o;
  o.scenario = kHealthy;
  o.runs = 3;
  o.first_seed = 5;
  o.envelope = e;
  const std::vector<Unit> units = DrawUnits(o);
  ASSERT_EQ(units.size(), 3u);
  // healthy.yaml runs 20 s: the trapezoid table (if drawn) is built for that duration.
  EXPECT_EQ(units[0].duty_cycle.overrides, DrawDutyCycle(e, 5, 20.0).overrides);
  EXPECT_EQ(units[2].duty_cycle.overrides, DrawDutyCycle(e, 7, 20.0).overrides);
}

TEST(DutyCycleEnvelope, VelocityLimitIsEnforcedOnTheDraw) {
  DutyCycleEnvelope e;  // sine only, the amplitude and frequency ranges
  e.max_velocity = 0.08;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const ema::Scenario s = ema::LoadScenarioFile(kHealthy, DrawDutyCycle(e, seed, 20.0).overrides);
    const sim::Profile& x = s.bed.command;
    EXPECT_LE(2.0 * M_PI * x.frequency * x.amplitude, 0.08 * (1.0 + 1e-12));
  }
}

TEST(DutyCycleEnvelope, BadFilesNameTheKey) {
  const std::string path = ::testing::TempDir() + "/bad-envelope.yaml";
  const auto expect = [&](const std::string& text, const std::string& what) {
    std::ofstream(path) << text;
    try {
      (void)LoadDutyCycleEnvelope(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(what), std::string::npos) << err.what();
    }
  };
  expect("format: emaphm-duty-cycle-envelope\nload: {lowe: [0, 1]}\n", "lowe");
  expect("format: emaphm-duty-cycle-envelope\nload: {low: [3, 1]}\n", "lo <= hi");
  expect("format: other\n", "emaphm-duty-cycle-envelope");
  expect(
      "format: emaphm-duty-cycle-envelope\nposition: {amplitude: [0.05, 0.06], "
      "frequency: [1, 2], max_velocity: 0.1}\n",
      "max_velocity");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace emaphm::workflow
