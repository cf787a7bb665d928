// Proof of equality of the generated on-board monitor (issue 16, docs/codegen.md): the bundled
// diagnosis scenarios (shortened) and a small campaign of dispersed units are simulated, and
// every sample is replayed through diagnosis::OnboardMonitor and through the generated C
// (compiled here with the host cc, -std=c99 -pedantic -Wall -Wextra -Werror -ffp-contract=off;
// and, when the tools are installed, cross-compiled for 32-bit ARM and run under qemu-arm).
// Both write the same record stream (libs/codegen/test/replay_main.c); the streams must be
// byte-identical, i.e. every double bit-identical and every detection and isolation at the same
// sample.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/codegen/monitor_codegen.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/onboard_monitor.h"
#include "emaphm/workflow/campaign.h"

namespace emaphm::codegen {
namespace {

namespace fs = std::filesystem;
namespace dx = emaphm::diagnosis;

const std::string kSrc = EMAPHM_SOURCE_DIR;
const std::string kConfig = kSrc + "/examples/diagnosis/landing-gear.yaml";
const std::string kScenarios = kSrc + "/examples/diagnosis/scenarios/";
const std::string kHarness = kSrc + "/libs/codegen/test/replay_main.c";
constexpr const char* kCFlags = "-std=c99 -pedantic -Wall -Wextra -Werror -ffp-contract=off -O2";

struct RunData {
  std::string name;
  std::vector<double> samples;  // 12 per sample, replay_main.c's order
};

bool HasTool(const std::string& tool) {
  return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

RunData ToRun(const std::string& name, const TimeSeries& ts, const dx::SignalNames& n) {
  const std::vector<std::string> names = {
      n.ram_position, n.motor_angle, n.phase_current[0],    n.phase_current[1], n.phase_current[2],
      n.bus_voltage,  n.bus_current, n.winding_temperature, n.load_force,       n.current_command};
  std::vector<const std::vector<double>*> cols;
  for (const auto& c : names) {
    const Channel* ch = ts.Find(c);
    EXPECT_NE(ch, nullptr) << c;
    cols.push_back(&ch->values);
  }
  const Channel* lim = ts.Find(n.current_limited);
  RunData r{name, {}};
  r.samples.reserve(ts.size() * 12);
  for (std::size_t k = 0; k < ts.size(); ++k) {
    r.samples.push_back(ts.time()[k]);
    for (const auto* c : cols) r.samples.push_back((*c)[k]);
    r.samples.push_back(lim != nullptr ? lim->values[k] : 0.0);
  }
  return r;
}

void Put(std::string* out, double v) {
  if (v != v) {
    const unsigned char nan[8] = {0, 0, 0, 0, 0, 0, 0xf8, 0x7f};
    out->append(reinterpret_cast<const char*>(nan), 8);
    return;
  }
  char b[8];
  std::memcpy(b, &v, 8);
  out->append(b, 8);
}
template <typename A>
void PutAll(std::string* out, const A& a) {
  for (const auto& v : a) Put(out, static_cast<double>(v));
}
// The generated C has the on-board monitor's four modes; demagnetization (the window pipeline's
// phase-asymmetry isolation, phase_asymmetry.h) is never set on board.
constexpr int kOnboardModes = 4;
static_assert(dx::kModeDemagnetization == kOnboardModes);
template <typename A>
void PutModes(std::string* out, const A& a) {
  for (int m = 0; m < kOnboardModes; ++m) Put(out, static_cast<double>(a[m]));
}

// The library side of replay_main.c's record stream; `first_alarm` gets, per mode, the first
// sample index at which the mode is active (-1 if never).
std::string LibraryReplay(const dx::OnboardModel& model, const RunData& run,
                          std::array<long, kOnboardModes>* first_alarm, int* jam_checks) {
  *jam_checks = 0;
  dx::OnboardMonitor mon(model);
  std::string out;
  first_alarm->fill(-1);
  for (std::size_t k = 0; k * 12 < run.samples.size(); ++k) {
    const double* v = &run.samples[k * 12];
    dx::MonitorSample s;
    s.t = v[0];
    s.ram_position = v[1];
    s.motor_angle = v[2];
    s.phase_current = {v[3], v[4], v[5]};
    s.bus_voltage = v[6];
    s.bus_current = v[7];
    s.winding_temperature = v[8];
    s.load_force = v[9];
    s.current_command = v[10];
    s.current_limited = v[11];
    const dx::MonitorOutput& o = mon.Step(s);
    Put(&out, o.updated ? 1.0 : 0.0);
    PutAll(&out, o.theta);
    PutAll(&out, o.sigma);
    if (!o.updated) continue;
    const dx::WindowDiagnosis& d = o.diagnosis;
    Put(&out, static_cast<double>(o.checks));
    PutAll(&out, d.indicators.value);
    PutAll(&out, d.indicators.sigma);
    PutAll(&out, d.exceed);
    PutAll(&out, d.alarm);
    PutModes(&out, d.mode_active);
    PutModes(&out, d.confidence);
    PutModes(&out, d.severity);
    PutModes(&out, d.severity_sigma);
    Put(&out, d.mode_mask);
    Put(&out, o.isolated_mode);
    const bool jam = d.mode_active[dx::kModeJam];
    Put(&out, jam ? 1.0 : 0.0);
    Put(&out, jam ? d.severity[dx::kModeJam] : 0.0);
    if (jam) ++(*jam_checks);
    EXPECT_FALSE(d.mode_active[dx::kModeDemagnetization]);
    for (int m = 0; m < kOnboardModes; ++m) {
      if (d.mode_active[m] && (*first_alarm)[m] < 0) (*first_alarm)[m] = static_cast<long>(k);
    }
  }
  return out;
}

// Per mode, the first sample index at which the C stream reports the mode active.
std::array<long, kOnboardModes> FirstAlarms(const std::string& stream) {
  std::array<long, kOnboardModes> first;
  first.fill(-1);
  auto get = [&](std::size_t at) {
    double v;
    std::memcpy(&v, stream.data() + at, 8);
    return v;
  };
  std::size_t at = 0;
  for (long k = 0; at + 72 <= stream.size(); ++k) {
    const bool updated = get(at) != 0.0;
    at += 72;
    if (!updated) continue;
    const std::size_t modes = at + 8 * (1 + 5 + 5 + 5 + 5);
    for (int m = 0; m < kOnboardModes; ++m) {
      if (get(modes + 8 * m) != 0.0 && first[m] < 0) first[m] = k;
    }
    at += 8 * 41;
  }
  return first;
}

class CodegenReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new fs::path(fs::temp_directory_path() / ("emaphm_codegen_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    model_ = new dx::OnboardModel(LoadMonitorModel(kConfig, 1000.0));
    const MonitorSources src = GenerateMonitor(*model_, "codegen_replay_test");
    WriteMonitorSources(src, (*dir_ / "gen").string());
    const dx::SignalNames names = dx::LoadDiagnosisConfig(kConfig).options.signals;
    // Bundled scenarios, shortened (every fault has begun and grown by then), and three
    // dispersed units of the winding-short scenario (the campaign sample).
    struct Job {
      std::string name, scenario;
      std::vector<std::string> overrides;
      int runs;
    };
    const std::vector<Job> jobs = {
        {"healthy", "healthy.yaml", {"duration=5"}, 1},
        {"winding-short", "winding-short.yaml", {"duration=17"}, 1},
        {"bearing-wear", "bearing-wear.yaml", {"duration=14"}, 1},
        {"combined", "combined.yaml", {"duration=12"}, 1},
        {"campaign-winding-short", "winding-short.yaml", {"duration=16"}, 3},
        {"jam", "../../scenarios/jam.yaml", {"duration=9"}, 1},  // 20 kN from 6 s
    };
    std::vector<std::future<std::vector<RunData>>> futures;
    for (const Job& j : jobs) {
      futures.push_back(std::async(std::launch::async, [j, names] {
        workflow::CampaignOptions o;
        o.scenario = kScenarios + j.scenario;
        o.runs = j.runs;
        o.first_seed = 21;
        o.overrides = j.overrides;
        if (j.runs > 1) {
          o.dispersions = workflow::ParseDispersions(
              {"test.motor.resistance=0.05", "test.bearing.coulomb=0.1",
               "test.screw.efficiency_forward=0.005", "test.motor.inertia=0.02"});
        }
        const auto sim = workflow::ScenarioFileSimulator(o);
        std::vector<RunData> runs;
        for (const workflow::Unit& u : workflow::DrawUnits(o)) {
          runs.push_back(
              ToRun(j.runs > 1 ? j.name + "-" + std::to_string(u.index) : j.name, sim(u), names));
        }
        return runs;
      }));
    }
    runs_ = new std::vector<RunData>();
    for (auto& f : futures) {
      for (RunData& r : f.get()) runs_->push_back(std::move(r));
    }
    for (const RunData& r : *runs_) {
      std::ofstream f(*dir_ / (r.name + ".in"), std::ios::binary);
      f.write(reinterpret_cast<const char*>(r.samples.data()),
              static_cast<std::streamsize>(r.samples.size() * sizeof(double)));
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete model_;
    delete runs_;
  }
  static int Sh(const std::string& cmd) { return std::system(cmd.c_str()); }
  static std::string Gen() { return (*dir_ / "gen").string(); }

  static fs::path* dir_;
  static dx::OnboardModel* model_;
  static std::vector<RunData>* runs_;
};
fs::path* CodegenReplay::dir_ = nullptr;
dx::OnboardModel* CodegenReplay::model_ = nullptr;
std::vector<RunData>* CodegenReplay::runs_ = nullptr;

TEST_F(CodegenReplay, HostCIsBitIdenticalToTheLibrary) {
  const std::string exe = (*dir_ / "replay_host").string();
  ASSERT_EQ(Sh(std::string(EMAPHM_C_COMPILER) + " " + kCFlags + " -I" + Gen() + " " + Gen() +
               "/monitor.c " + kHarness + " -lm -o " + exe),
            0);
  int runs_with_detection = 0;
  for (const RunData& r : *runs_) {
    const fs::path in = *dir_ / (r.name + ".in"), out = *dir_ / (r.name + ".host");
    ASSERT_EQ(Sh(exe + " " + in.string() + " " + out.string()), 0) << r.name;
    std::array<long, kOnboardModes> lib_first;
    int jam_checks = 0;
    const std::string lib = LibraryReplay(*model_, r, &lib_first, &jam_checks);
    if (r.name == "jam") {
      EXPECT_GT(jam_checks, 0) << "the stalled jam is not exercised";
    } else {
      EXPECT_EQ(jam_checks, 0) << r.name;
    }
    const std::string c = ReadBytes(out);
    ASSERT_EQ(lib.size(), c.size()) << r.name;
    const auto mismatch = std::mismatch(lib.begin(), lib.end(), c.begin());
    EXPECT_TRUE(mismatch.first == lib.end())
        << r.name << ": first differing byte at " << (mismatch.first - lib.begin());
    EXPECT_EQ(FirstAlarms(c), lib_first) << r.name;
    bool any = false;
    for (long k : lib_first) any = any || k >= 0;
    runs_with_detection += any ? 1 : 0;
    std::printf("%-26s %7zu samples, first alarm sample per mode: %ld %ld %ld %ld\n",
                r.name.c_str(), r.samples.size() / 12, lib_first[0], lib_first[1], lib_first[2],
                lib_first[3]);
  }
  EXPECT_EQ(runs_->size(), 8u);
  // Not a vacuous comparison: faults are detected in the faulty runs, none in the healthy one.
  EXPECT_GE(runs_with_detection, 5);
}

TEST_F(CodegenReplay, ArmUnderQemuMatchesTheHost) {
  if (!HasTool("arm-linux-gnueabihf-gcc") || !HasTool("qemu-arm")) {
    GTEST_SKIP() << "arm-linux-gnueabihf-gcc or qemu-arm missing (Debian gcc-arm-linux-gnueabihf, "
                    "qemu-user; scripts/install-deps.sh): the 32-bit ARM replay is skipped";
  }
  const std::string host = (*dir_ / "replay_host2").string();
  const std::string arm = (*dir_ / "replay_arm").string();
  ASSERT_EQ(Sh(std::string(EMAPHM_C_COMPILER) + " " + kCFlags + " -I" + Gen() + " " + Gen() +
               "/monitor.c " + kHarness + " -lm -o " + host),
            0);
  ASSERT_EQ(Sh(std::string("arm-linux-gnueabihf-gcc ") + kCFlags + " -mthumb -static -I" + Gen() +
               " " + Gen() + "/monitor.c " + kHarness + " -lm -o " + arm),
            0);
  for (const RunData& r : *runs_) {
    const fs::path in = *dir_ / (r.name + ".in");
    const fs::path h = *dir_ / (r.name + ".h2"), a = *dir_ / (r.name + ".arm");
    ASSERT_EQ(Sh(host + " " + in.string() + " " + h.string()), 0);
    ASSERT_EQ(Sh("qemu-arm " + arm + " " + in.string() + " " + a.string()), 0) << r.name;
    const std::string hb = ReadBytes(h), ab = ReadBytes(a);
    ASSERT_EQ(hb.size(), ab.size()) << r.name;
    EXPECT_TRUE(hb == ab) << r.name << ": ARM output differs from the host's";
    EXPECT_EQ(FirstAlarms(hb), FirstAlarms(ab)) << r.name;
  }
}

// Its own fixture: generating needs no simulated runs.
TEST(CodegenStatic, CppcheckReportsNothing) {
  if (!HasTool("cppcheck")) {
    GTEST_SKIP() << "cppcheck missing (Debian cppcheck; scripts/install-deps.sh)";
  }
  const fs::path dir =
      fs::temp_directory_path() / ("emaphm_codegen_cppcheck_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  WriteMonitorSources(GenerateMonitor(LoadMonitorModel(kConfig, 1000.0), "cppcheck"),
                      (dir / "gen").string());
  const fs::path log = dir / "cppcheck.log";
  const int rc = std::system(
      ("cppcheck -q --std=c99 --enable=warning,style,performance,portability "
       "--error-exitcode=1 -I" +
       (dir / "gen").string() + " " + (dir / "gen" / "monitor.c").string() + " 2> " + log.string())
          .c_str());
  const std::string report = ReadBytes(log);
  fs::remove_all(dir);
  EXPECT_EQ(rc, 0) << report;
  EXPECT_EQ(report, "");
}

}  // namespace
}  // namespace emaphm::codegen
