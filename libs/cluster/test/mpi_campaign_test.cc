// Campaigns across MPI ranks (mpirun from Debian's OpenMPI): 2 ranks x 1 thread and 3 ranks x 2
// threads store the result tables of a one-process campaign; a campaign stopped under MPI and
// resumed under MPI gives the same tables; diverging and throwing runs on any rank are recorded
// and the campaign goes on; ranks that read different specs are refused before any store exists;
// a store of another spec is refused on --resume with exit code 2 on every rank.
//
// The test binary is also its own MPI program: with EMAPHM_MPI_CHILD set (by the tests, through
// mpirun -x) it runs one campaign as a rank and exits before GoogleTest starts.
#include "emaphm/cluster/mpi_campaign.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/workflow/campaign_store.h"

namespace emaphm::cluster {
namespace {

namespace fs = std::filesystem;
namespace wf = emaphm::workflow;

const std::string kSrc = EMAPHM_SOURCE_DIR;

std::string SpecText(const std::string& extra = "") {
  return "name: mpi\n"
         "model: " + kSrc + "/examples/models/ema-generic.yaml\n"
         "diagnosis: " + kSrc + "/examples/diagnosis/landing-gear.yaml\n"
         "scenario: " + kSrc + "/examples/diagnosis/scenarios/healthy.yaml\n"
         "failure_modes: [motor.winding_short, motor.bearing_wear, lvdt.bias]\n"
         "levels: 2\n"
         "onset: {time: 1.5}\n"
         "duration: 3\n"
         "seed: 11\n"
         "dispersion: {test.motor.resistance: 0.03}\n"
         "healthy: {runs: 2}\n"
         "diagnosis_outputs:\n"
         "  winding_short: {failure_modes: [motor.winding_short], algorithm: diag.winding_estimator,"
         " severity: {scale: -1, offset: 1}}\n"
         "  bearing_wear: {failure_modes: [motor.bearing_wear]}\n"
         "  position_sensor: {failure_modes: [lvdt.bias]}\n" + extra;
}

// Run 0 diverges and run 5 throws, wherever they run.
ema::RunResult Injected(const wf::PlannedRun& run, const ema::RunSetup& setup,
                        const ema::ScenarioRunner& runner, const std::function<void(double)>& p) {
  if (run.id == 0) {
    ema::RunResult r;
    r.summary.sim.termination = sim::Termination::kNonFinite;
    r.summary.sim.message = "state 3 is NaN at t = 0.7 s";
    r.summary.sim.end_time = 0.7;
    return r;
  }
  if (run.id == 5) throw std::runtime_error("injected failure");
  return runner.Run(setup, p);
}

// --- the child: one rank of a campaign ------------------------------------------------------
// EMAPHM_MPI_CHILD = "store|spec|threads|max_runs|resume|inject"; EMAPHM_MPI_SPEC_<rank>
// overrides the spec of that rank.
int ChildMain(const std::string& cfg) {
  std::vector<std::string> f;
  std::stringstream ss(cfg);
  for (std::string item; std::getline(ss, item, '|');) f.push_back(item);
  if (f.size() != 6) return 3;
  const MpiSession session;
  std::string spec_path = f[1];
  if (const char* s = std::getenv(("EMAPHM_MPI_SPEC_" + std::to_string(session.rank())).c_str())) {
    spec_path = s;
  }
  try {
    const wf::CampaignSpec spec = wf::LoadCampaignSpec(spec_path);
    wf::CampaignRunOptions o;
    o.threads = std::stoi(f[2]);
    o.max_runs = std::stoll(f[3]);
    o.resume = f[4] == "1";
    if (f[5] == "1") o.simulate = Injected;
    const wf::CampaignRunSummary s = RunFaultCampaignMpi(session, spec, f[0], o);
    // Rank 0 counts every run stored; the others, the runs they executed.
    if (session.rank() == 0 && o.max_runs == 0 && s.ran + s.already_done != s.planned) return 4;
  } catch (const PeerFailure& e) {
    return e.exit_code();
  } catch (const InputError&) {
    return 2;
  } catch (const std::exception&) {
    return 1;
  }
  return 0;
}

const int kChild = [] {
  if (const char* cfg = std::getenv("EMAPHM_MPI_CHILD")) std::exit(ChildMain(cfg));
  return 0;
}();

// --- the tests --------------------------------------------------------------------------------
class MpiCampaign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("emaphm_mpi_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    spec_ = Write("c.yaml", SpecText());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string P(const std::string& n) const { return (dir_ / n).string(); }
  static std::string Tables(const std::string& store) {
    return wf::ResultTablesText(wf::CampaignStore::OpenReadOnly(store).ReadRuns());
  }
  // mpirun -n ranks <this test binary> as a campaign rank; returns its exit status.
  int Mpirun(int ranks, const std::string& store, int threads, int max_runs = 0, bool resume = false,
             bool inject = false, const std::string& rank1_spec = "") const {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // CI machines run as root
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);  // no ptrace in containers
    ::setenv("EMAPHM_MPI_CHILD",
             (store + "|" + spec_ + "|" + std::to_string(threads) + "|" + std::to_string(max_runs) +
              "|" + (resume ? "1" : "0") + "|" + (inject ? "1" : "0"))
                 .c_str(),
             1);
    std::string cmd = std::string(EMAPHM_MPIEXEC) + " -n " + std::to_string(ranks) +
                      " --oversubscribe -x EMAPHM_MPI_CHILD";
    if (!rank1_spec.empty()) {
      ::setenv("EMAPHM_MPI_SPEC_1", rank1_spec.c_str(), 1);
      cmd += " -x EMAPHM_MPI_SPEC_1";
    }
    cmd += " " + fs::read_symlink("/proc/self/exe").string() + " > " + P("mpirun.log") + " 2>&1";
    const int status = std::system(cmd.c_str());
    ::unsetenv("EMAPHM_MPI_CHILD");
    ::unsetenv("EMAPHM_MPI_SPEC_1");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string Log() const {
    std::ifstream in(P("mpirun.log"));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string Reference(bool inject = false) const {
    wf::CampaignRunOptions o;
    o.threads = 1;
    if (inject) o.simulate = Injected;
    (void)wf::RunFaultCampaign(wf::LoadCampaignSpec(spec_), P("ref.sqlite"), o);
    return Tables(P("ref.sqlite"));
  }
  fs::path dir_;
  std::string spec_;
};

TEST_F(MpiCampaign, RanksAndThreadsGiveTheOneProcessTables) {
  const std::string ref = Reference();
  ASSERT_GT(std::count(ref.begin(), ref.end(), '\n'), 8) << ref;  // 8 runs and their detections
  ASSERT_EQ(Mpirun(2, P("two.sqlite"), 1), 0) << Log();
  EXPECT_EQ(Tables(P("two.sqlite")), ref);
  ASSERT_EQ(Mpirun(3, P("three.sqlite"), 2), 0) << Log();
  EXPECT_EQ(Tables(P("three.sqlite")), ref);
}

TEST_F(MpiCampaign, StoppedCampaignResumesUnderMpiToTheSameTables) {
  const std::string ref = Reference();
  ASSERT_EQ(Mpirun(2, P("cut.sqlite"), 1, /*max_runs=*/3), 0) << Log();
  EXPECT_EQ(wf::CampaignStore::OpenReadOnly(P("cut.sqlite")).CompletedRuns().size(), 3u);
  ASSERT_EQ(Mpirun(2, P("cut.sqlite"), 1, 0, /*resume=*/true), 0) << Log();
  EXPECT_EQ(Tables(P("cut.sqlite")), ref);
}

TEST_F(MpiCampaign, FailingRunsOnAnyRankAreRecordedAndTheCampaignGoesOn) {
  const std::string ref = Reference(/*inject=*/true);
  ASSERT_EQ(Mpirun(2, P("f.sqlite"), 2, 0, false, /*inject=*/true), 0) << Log();
  EXPECT_EQ(Tables(P("f.sqlite")), ref);
  const auto runs = wf::CampaignStore::OpenReadOnly(P("f.sqlite")).ReadRuns();
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].status, wf::RunStatus::kDiverged);
  EXPECT_EQ(runs[5].status, wf::RunStatus::kError);
  EXPECT_EQ(runs[5].message, "injected failure");
  EXPECT_EQ(runs[6].status, wf::RunStatus::kOk);
}

TEST_F(MpiCampaign, RanksReadingDifferentSpecsAreRefusedBeforeAnyStore) {
  const std::string other = Write("other.yaml", SpecText("replicates: 2\n"));
  EXPECT_EQ(Mpirun(2, P("x.sqlite"), 1, 0, false, false, other), 2) << Log();
  EXPECT_FALSE(fs::exists(P("x.sqlite")));
}

TEST_F(MpiCampaign, ResumeOfAStoreOfAnotherSpecExitsTwoOnEveryRank) {
  wf::CampaignRunOptions o;
  o.max_runs = 1;
  (void)wf::RunFaultCampaign(wf::LoadCampaignSpec(Write("other.yaml", SpecText("replicates: 2\n"))),
                             P("o.sqlite"), o);
  EXPECT_EQ(Mpirun(2, P("o.sqlite"), 1, 0, /*resume=*/true), 2) << Log();
  EXPECT_EQ(wf::CampaignStore::OpenReadOnly(P("o.sqlite")).CompletedRuns().size(), 1u);
}

}  // namespace
}  // namespace emaphm::cluster
