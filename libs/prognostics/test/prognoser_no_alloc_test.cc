// Proof that a prognoser update and a prediction allocate no memory once the data exists: a
// counting global operator new in this test executable counts every allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "counting_new.h"
#include "emaphm/prognostics/prognoser.h"

namespace emaphm::prognostics {
namespace {

namespace dg = emaphm::degradation;

TEST(NoAllocation, UpdateAndPredict) {
  for (dg::Mechanism mech : {dg::Mechanism::kInsulation, dg::Mechanism::kBearingWear}) {
    dg::ProgressionModel p = dg::DefaultProgression(mech);
    p.insulation.reference_life = 1e3;
    p.wear.rate_volatility = 1e-4;  // the segmented prediction path
    dg::Usage u;
    u.segments = {{"a", 0.5, {400.0, 2000.0, 0.05}}, {"b", 0.5, {350.0, 500.0, 0.02}}};
    PrognoserOptions o;
    o.end_of_life_severity = 0.1;
    const PrognoserModel model = MakePrognoserModel(p, u, o);
    PrognoserData data(model);
    Initialize(model, &data, 0.0);
    RulPrediction out;
    const long before = test::g_allocations.load();
    for (int k = 1; k <= 50; ++k) {
      Update(model, &data, 1e3 * k, 2e-3 * k, 1e-3);
      Predict(model, &data, &out);
    }
    (void)Estimate(model, data);
    const long during = test::g_allocations.load() - before;
    EXPECT_EQ(during, 0) << EnumName(mech);
    EXPECT_GT(data.resamplings, 0) << EnumName(mech);
  }
  std::vector<double> probe(10);  // the counter works
  EXPECT_GT(test::g_allocations.load(), 0);
  EXPECT_EQ(probe.size(), 10u);
}

}  // namespace
}  // namespace emaphm::prognostics
