// Fault-insertion campaigns end to end on a small spec: the plan and its seeds depend only on
// the spec; 1 and 2 threads give the same result tables; an interrupted campaign resumed gives
// the tables of an uninterrupted one; a diverging, a throwing and a timed-out run are recorded
// with their status and the campaign goes on; bad specs and a store of another spec are input
// errors, and a bad spec creates no store.
#include "emaphm/workflow/campaign_run.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/workflow/campaign_store.h"

namespace emaphm::workflow {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = EMAPHM_SOURCE_DIR;

std::string SpecText(const std::string& extra = "") {
  return "name: small\n"
         "model: " + kSrc + "/examples/models/ema-generic.yaml\n"
         "diagnosis: " + kSrc + "/examples/diagnosis/landing-gear.yaml\n"
         "scenario: " + kSrc + "/examples/diagnosis/scenarios/healthy.yaml\n"
         "failure_modes: [motor.winding_short, motor.bearing_wear, lvdt.bias]\n"
         "levels: 1\n"
         "onset: {time: 2.5}\n"
         "duration: 5\n"
         "seed: 3\n"
         "dispersion: {test.motor.resistance: 0.03}\n"
         "healthy: {runs: 1}\n"
         "diagnosis_outputs:\n"
         "  winding_short: {failure_modes: [motor.winding_short], algorithm: diag.winding_estimator,"
         " severity: {scale: -1, offset: 1}}\n"
         "  bearing_wear: {failure_modes: [motor.bearing_wear]}\n"
         "  position_sensor: {failure_modes: [lvdt.bias]}\n" + extra;
}

class CampaignRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("emaphm_campaign_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Tables(const std::string& store) {
    return ResultTablesText(CampaignStore::OpenReadOnly(store).ReadRuns());
  }
  fs::path dir_;
};

TEST_F(CampaignRun, PlanAndSeedsFollowTheSpec) {
  const CampaignSpec spec = LoadCampaignSpec(Write("c.yaml", SpecText()));
  const std::vector<PlannedRun> plan = PlanCampaign(spec);
  ASSERT_EQ(plan.size(), 4u);  // 3 modes x 1 level x 1 replicate + 1 healthy
  EXPECT_EQ(plan[0].name, "motor.winding_short/L0/nominal/R0");
  // One level: the midpoint of severity_range [0.7, 0.98].
  EXPECT_DOUBLE_EQ(plan[0].severity, 0.84);
  EXPECT_EQ(plan[3].name, "healthy/nominal/R0");
  EXPECT_EQ(plan[3].seed, RandomStream(3, "campaign.run.healthy/nominal/R0").NextU64());
  const auto faults = FaultsOf(spec, plan[1]);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].target, "test.bearing.friction");
  EXPECT_EQ(faults[0].kind, sim::FaultKind::kOffset);
  EXPECT_DOUBLE_EQ(faults[0].envelope.start, 2.5);
  EXPECT_TRUE(FaultsOf(spec, plan[3]).empty());
  // Dispersion: p = p0 (1 + 0.03 N), N the first normal of the run's own stream.
  RandomStream rs(plan[2].seed, "dispersion.test.motor.resistance");
  ASSERT_EQ(plan[2].parameters.size(), 1u);
  EXPECT_DOUBLE_EQ(plan[2].parameters[0].second, 1.2 * (1.0 + 0.03 * rs.Normal()));
  EXPECT_EQ(spec.hash.size(), 16u);
}

TEST_F(CampaignRun, ThreadsAndInterruptionsGiveTheSameTables) {
  const CampaignSpec spec = LoadCampaignSpec(Write("c.yaml", SpecText()));
  CampaignRunOptions one;
  const CampaignRunSummary a = RunFaultCampaign(spec, Path("one.sqlite"), one);
  EXPECT_EQ(a.ran, 4);
  EXPECT_EQ(a.by_status[0], 4);
  CampaignRunOptions two;
  two.threads = 2;
  (void)RunFaultCampaign(spec, Path("two.sqlite"), two);
  const std::string ref = Tables(Path("one.sqlite"));
  EXPECT_EQ(Tables(Path("two.sqlite")), ref);

  CampaignRunOptions cut = two;
  cut.max_runs = 1;
  EXPECT_EQ(RunFaultCampaign(spec, Path("cut.sqlite"), cut).ran, 1);
  EXPECT_EQ(CampaignStore::OpenReadOnly(Path("cut.sqlite")).CompletedRuns().size(), 1u);
  CampaignRunOptions resume = two;
  resume.resume = true;
  const CampaignRunSummary r = RunFaultCampaign(spec, Path("cut.sqlite"), resume);
  EXPECT_EQ(r.already_done, 1);
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(Tables(Path("cut.sqlite")), ref);

  // The injected winding short is detected and isolated, and its severity sized.
  const auto runs = CampaignStore::OpenReadOnly(Path("one.sqlite")).ReadRuns();
  EXPECT_TRUE(runs[0].detected);
  EXPECT_EQ(runs[0].isolated_output, "winding_short");
  EXPECT_NEAR(runs[0].estimated_severity, 1.0 - 0.84, 0.05);
  EXPECT_EQ(runs[3].false_alarms, 0);
}

// max_runs keeps the first runs of the plan, whichever thread finishes first: run 1 is slow, so
// the other thread finishes runs 0 and 2 before it (a stop counted on stored runs kept 0 and 2).
TEST_F(CampaignRun, MaxRunsKeepsTheFirstRunsOfThePlanWhateverFinishesFirst) {
  const CampaignSpec spec = LoadCampaignSpec(Write("c.yaml", SpecText()));
  CampaignRunOptions o;
  o.threads = 2;
  o.max_runs = 2;
  o.simulate = [](const PlannedRun& run, const ema::RunSetup&, const ema::ScenarioRunner&,
                  const std::function<void(double)>&) {
    if (run.id == 1) std::this_thread::sleep_for(std::chrono::milliseconds(400));
    ema::RunResult r;
    r.summary.sim.termination = sim::Termination::kNonFinite;
    r.summary.sim.message = "stub";
    return r;
  };
  EXPECT_EQ(RunFaultCampaign(spec, Path("m.sqlite"), o).ran, 2);
  EXPECT_EQ(CampaignStore::OpenReadOnly(Path("m.sqlite")).CompletedRuns(),
            (std::vector<int64_t>{0, 1}));
}

TEST_F(CampaignRun, FailingRunsAreRecordedAndTheCampaignGoesOn) {
  const CampaignSpec spec = LoadCampaignSpec(Write("c.yaml", SpecText()));
  CampaignRunOptions o;
  o.threads = 2;
  o.simulate = [](const PlannedRun& run, const ema::RunSetup& setup,
                  const ema::ScenarioRunner& runner, const std::function<void(double)>& progress) {
    if (run.id == 0) {
      ema::RunResult r;
      r.summary.sim.termination = sim::Termination::kNonFinite;
      r.summary.sim.message = "state 3 is NaN at t = 1.2 s";
      r.summary.sim.end_time = 1.2;
      return r;
    }
    if (run.id == 1) throw std::runtime_error("injected failure");
    return runner.Run(setup, progress);
  };
  const CampaignRunSummary s = RunFaultCampaign(spec, Path("f.sqlite"), o);
  EXPECT_EQ(s.ran, 4);
  EXPECT_EQ(s.by_status[static_cast<int>(RunStatus::kDiverged)], 1);
  EXPECT_EQ(s.by_status[static_cast<int>(RunStatus::kError)], 1);
  EXPECT_EQ(s.by_status[static_cast<int>(RunStatus::kOk)], 2);
  const auto runs = CampaignStore::OpenReadOnly(Path("f.sqlite")).ReadRuns();
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].status, RunStatus::kDiverged);
  EXPECT_NE(runs[0].message.find("non_finite: state 3 is NaN"), std::string::npos);
  EXPECT_DOUBLE_EQ(runs[0].simulated_s, 1.2);
  EXPECT_EQ(runs[1].status, RunStatus::kError);
  EXPECT_EQ(runs[1].message, "injected failure");
  EXPECT_EQ(runs[2].status, RunStatus::kOk);
}

TEST_F(CampaignRun, TimeLimitStopsTheRunInsideTheSimulation) {
  const CampaignSpec spec =
      LoadCampaignSpec(Write("c.yaml", SpecText("time_limit: 1.0e-6\n")));
  const CampaignRunSummary s = RunFaultCampaign(spec, Path("t.sqlite"), {});
  EXPECT_EQ(s.by_status[static_cast<int>(RunStatus::kTimeout)], 4);
  const auto runs = CampaignStore::OpenReadOnly(Path("t.sqlite")).ReadRuns();
  EXPECT_NE(runs[0].message.find("simulation exceeded the time limit"), std::string::npos);
  EXPECT_LT(runs[0].wall_s, 1.0);  // stopped, not run to the end
}

TEST_F(CampaignRun, ResumeRefusesAStoreOfAnotherSpec) {
  const CampaignSpec a = LoadCampaignSpec(Write("a.yaml", SpecText()));
  CampaignRunOptions cut;
  cut.max_runs = 1;
  (void)RunFaultCampaign(a, Path("a.sqlite"), cut);
  const CampaignSpec b = LoadCampaignSpec(Write("b.yaml", SpecText("replicates: 2\n")));
  CampaignRunOptions resume;
  resume.resume = true;
  EXPECT_NE(a.hash, b.hash);
  try {
    (void)RunFaultCampaign(b, Path("a.sqlite"), resume);
    FAIL() << "resumed a store of another spec";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another campaign spec"), std::string::npos);
  }
  EXPECT_EQ(CampaignStore::OpenReadOnly(Path("a.sqlite")).CompletedRuns().size(), 1u);
  EXPECT_THROW((void)RunFaultCampaign(a, Path("missing.sqlite"), resume), InputError);
}

// A file that is not a store is bad input, whether SQLite rejects it when the first statement
// is prepared (a text file) or it is a database without the campaign table (an empty file, as a
// store being created by another process looks for an instant). Under LeakSanitizer this also
// checks that the refused connection is closed.
TEST_F(CampaignRun, OpeningAFileThatIsNotAStoreIsBadInput) {
  for (const char* text : {"not a database, only text\n", ""}) {
    const std::string path = Path("not-a-store.sqlite");
    std::ofstream(path) << text;
    try {
      (void)CampaignStore::OpenReadOnly(path);
      FAIL() << "opened '" << text << "' as a store";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not a campaign store"), std::string::npos) << e.what();
    }
  }
}

std::string SpecError(const std::string& text, const std::string& path) {
  std::ofstream(path) << text;
  try {
    (void)LoadCampaignSpec(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(CampaignRun, BadSpecsNameFileLineColumnAndKey) {
  const std::string p = Path("bad.yaml");
  std::string e = SpecError(SpecText("replicate: 2\n"), p);
  EXPECT_NE(e.find("bad.yaml:16:1"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'replicates'"), std::string::npos) << e;
  std::string t = SpecText();
  t.replace(t.find("lvdt.bias]\nlevels"), 9, "lvdt.bais");
  e = SpecError(t, p);
  EXPECT_NE(e.find("did you mean 'lvdt.bias'"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.yaml:5:"), std::string::npos) << e;
  e = SpecError(SpecText("severities: {motor.winding_short: [1.5]}\n"), p);
  EXPECT_NE(e.find("outside its valid range"), std::string::npos) << e;
  e = SpecError(SpecText("envelope: {ranges: {profiles.position.amplitud: [0.01, 0.02]}}\n"), p);
  EXPECT_NE(e.find("bad.yaml:16:20"), std::string::npos) << e;
  e = SpecError(SpecText("dispersion2: 1\n"), p);
  EXPECT_NE(e.find("dispersion2"), std::string::npos) << e;
  t = SpecText();
  t.replace(t.find("onset: {time: 2.5}"), 18, "onset: {time: 9.0}");
  EXPECT_NE(SpecError(t, p).find("before the end of the run"), std::string::npos);
  EXPECT_FALSE(fs::exists(Path("none.sqlite")));
}

}  // namespace
}  // namespace emaphm::workflow
