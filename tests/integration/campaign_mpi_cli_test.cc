// `mpirun -n 2 emaphm campaign run SPEC -o STORE`: the CLI finds itself under MPI, runs one thread
// per rank, stores the tables of a one-process run, and only rank 0 prints its summary line.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_harness.h"
#include "emaphm/workflow/campaign_store.h"

namespace emaphm::cli {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = EMAPHM_SOURCE_DIR;

TEST(CampaignMpiCli, TwoRanksStoreTheOneProcessTablesAndRankZeroReports) {
  const fs::path dir = fs::temp_directory_path() / ("emaphm_mpi_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string spec = (dir / "c.yaml").string();
  std::ofstream(spec) << "name: mpi-cli\n"
                         "model: " + kSrc + "/examples/models/ema-generic.yaml\n"
                         "diagnosis: " + kSrc + "/examples/diagnosis/landing-gear.yaml\n"
                         "scenario: " + kSrc + "/examples/diagnosis/scenarios/healthy.yaml\n"
                         "failure_modes: [motor.winding_short, lvdt.bias]\n"
                         "levels: 1\n"
                         "onset: {time: 1.5}\n"
                         "duration: 3\n"
                         "seed: 21\n"
                         "healthy: {runs: 1}\n"
                         "diagnosis_outputs:\n"
                         "  winding_short: {failure_modes: [motor.winding_short], "
                         "severity: {scale: -1, offset: 1}}\n"
                         "  position_sensor: {failure_modes: [lvdt.bias]}\n";
  const std::string ref = (dir / "ref.sqlite").string(), two = (dir / "two.sqlite").string();
  ASSERT_EQ(test::RunCliCaptured({"campaign", "run", spec, "-o", ref, "--threads", "1"}).code, 0);

  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);
  const std::string out = (dir / "out.txt").string();
  const std::string cmd = std::string(EMAPHM_MPIEXEC) + " -n 2 --oversubscribe " +
                          EMAPHM_BINARY_DIR + "/apps/emaphm/emaphm campaign run " + spec + " -o " +
                          two + " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text.str();
  const auto tables = [](const std::string& s) {
    return workflow::ResultTablesText(workflow::CampaignStore::OpenReadOnly(s).ReadRuns());
  };
  EXPECT_EQ(tables(two), tables(ref));
  const std::string printed = text.str();
  EXPECT_NE(printed.find("3 runs planned, 0 already stored, 3 run now in"), std::string::npos)
      << printed;
  EXPECT_NE(printed.find("(2 MPI ranks x 1 threads): 3 ok"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("runs planned"), printed.rfind("runs planned")) << "printed by every rank";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace emaphm::cli
