// Item 7 of issue 14 on real data: the Cranfield spalling stages 1-8 (plus the normal runs as
// stage 0) tracked by a linear health indicator (prognostics/health_indicator.h), fitted per
// load on runs 1-4 (ridge chosen by leave-one-run-out cross-validation within those runs) and
// scored on runs 5-7, which it never saw. The cycle features come from the rig code in
// libs/validation (cycle.h, features.h). The data set validates progression tracking, not RUL (the stages have no time
// axis). Figures are printed for docs/prognostics.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "emaphm/validation/cycle.h"
#include "emaphm/validation/features.h"
#include "emaphm/io/cranfield_import.h"
#include "emaphm/prognostics/health_indicator.h"

namespace emaphm::prognostics {
namespace {

namespace vd = emaphm::validation;

struct Cycle {
  double stage, load;
  int run;
  std::vector<double> features;
};

std::vector<Cycle> LoadSpallingStages() {
  const std::string dir = std::string(EMAPHM_SHARED_DIR) + "/data/cranfield-linear-actuator/";
  std::vector<Cycle> out;
  for (int stage = 0; stage <= 8; ++stage) {
    const std::string file =
        stage == 0 ? "normal.csv" : "spalling" + std::to_string(stage) + ".csv";
    const io::RecordedCyclesFile f = io::ReadCranfieldFile(dir + file);
    for (const TimeSeries& ts : f.cycles) {
      const vd::RigCycle c = vd::RigCycleFromTimeSeries(ts);
      out.push_back({static_cast<double>(stage), c.load, c.run,
                     vd::ComputeCycleFeatures(c, vd::SegmentCycle(c))});
    }
  }
  return out;
}

TEST(PrognosticsCranfield, SpallingStageIndicatorIsMonotonicOnUnseenRuns) {
  const std::vector<Cycle> cycles = LoadSpallingStages();
  ASSERT_EQ(cycles.size(), 9u * 105u);  // 7 runs x 3 loads x 5 cycles per stage
  std::map<double, std::vector<const Cycle*>> by_load;
  for (const Cycle& c : cycles) by_load[c.load].push_back(&c);
  const std::vector<double> ridges = {0.01, 0.03, 0.1, 0.3, 1.0, 3.0};
  std::vector<double> all_stage, all_hi;
  for (const auto& [load, list] : by_load) {
    std::vector<std::vector<double>> x;
    std::vector<double> s;
    std::vector<int> run;
    for (const Cycle* c : list) {
      if (c->run > 4) continue;
      x.push_back(c->features);
      s.push_back(c->stage);
      run.push_back(c->run);
    }
    double ridge = 0.0;
    const HealthIndicator hi = FitHealthIndicatorCrossValidated(x, s, run, ridges, &ridge);
    std::vector<double> stage, value;
    for (const Cycle* c : list) {
      if (c->run <= 4) continue;
      stage.push_back(c->stage);
      value.push_back(hi.Evaluate(c->features));
    }
    const MonotonicityReport m = Monotonicity(stage, value);
    std::printf(
        "load %+.0f N: ridge %g, %d unseen cycles, rho cycles %.3f, rho stage medians "
        "%.3f; medians",
        load, ridge, m.cycles, m.rho_cycles, m.rho_stage_medians);
    for (double v : m.median) std::printf(" %.2f", v);
    std::printf("\n");
    EXPECT_EQ(m.cycles, 135);  // runs 5-7 x 5 cycles x 9 stages
    EXPECT_GT(m.rho_stage_medians, 0.8) << load;
    EXPECT_GT(m.rho_cycles, 0.6) << load;
    all_stage.insert(all_stage.end(), stage.begin(), stage.end());
    all_hi.insert(all_hi.end(), value.begin(), value.end());
  }
  const MonotonicityReport all = Monotonicity(all_stage, all_hi);
  std::printf("all loads: %d unseen cycles, rho cycles %.3f, rho stage medians %.3f\n", all.cycles,
              all.rho_cycles, all.rho_stage_medians);
  EXPECT_GE(all.rho_stage_medians, 0.9);
  EXPECT_GT(all.rho_cycles, 0.75);
}

}  // namespace
}  // namespace emaphm::prognostics
