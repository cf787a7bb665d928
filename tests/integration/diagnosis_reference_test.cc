// Reference behaviours of the model-based diagnosis (issue 4) on the simulator's output: the
// bundled scenarios in examples/diagnosis/scenarios/ are simulated with `emaphm simulate`, the
// bundled config is calibrated on two healthy runs with `emaphm diagnose calibrate`, and the
// per-window results are checked against the injected fault truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "run_cli.h"
#include "emaphm/core/json.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/io/hdf5.h"

namespace emaphm::diagnosis {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = EMAPHM_SOURCE_DIR;
const std::string kConfig = kSrc + "/examples/diagnosis/landing-gear.yaml";
const std::string kScenarios = kSrc + "/examples/diagnosis/scenarios/";

int Cli(const std::vector<std::string>& args) { return cli::RunCliArgs(args); }

class DiagnosisReference : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(
        (fs::temp_directory_path() / ("emaphm_diag_ref_" + std::to_string(::getpid()))).string());
    fs::create_directories(*dir_);
    for (int seed : {1, 2}) {
      ASSERT_EQ(Cli({"simulate", kScenarios + "healthy.yaml", "-o",
                     Path("h" + std::to_string(seed)), "--set", "seed=" + std::to_string(seed)}),
                0);
    }
    ASSERT_EQ(
        Cli({"diagnose", "calibrate", kConfig, Path("h1"), Path("h2"), "-o", *dir_ + "/cal.json"}),
        0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Path(const std::string& stem) { return *dir_ + "/" + stem + ".h5"; }

  static DiagnosisResult Diagnose(const std::string& scenario, const std::string& stem,
                                  std::vector<std::string> sets = {}) {
    std::vector<std::string> args = {"simulate", kScenarios + scenario, "-o", Path(stem)};
    for (const auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    EXPECT_EQ(Cli(args), 0);
    const DiagnosisConfig cfg = LoadDiagnosisConfig(kConfig);
    const Calibration cal = CalibrationFromJson(ReadJsonFile(*dir_ + "/cal.json"), "cal");
    const TimeSeries ts = io::ReadTimeSeriesHdf5(Path(stem));
    const SampleData d = ExtractSamples(ts, cfg.options.signals, cfg.options.extract);
    return diagnosis::Diagnose(d, cal, cfg.options);
  }

  // Median of a mode's severity over identifiable windows lying inside [t0, t1].
  static double Median(const DiagnosisResult& r, int mode, double t0, double t1,
                       int* count = nullptr) {
    std::vector<double> v;
    for (const auto& w : r.windows) {
      if (w.estimate.t_start < t0 || w.estimate.t_end > t1) continue;
      const double s = w.diagnosis.severity[mode];
      if (std::isfinite(s)) v.push_back(s);
    }
    if (count != nullptr) *count = static_cast<int>(v.size());
    if (v.empty()) return NAN;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  static bool ActiveAt(const DiagnosisResult& r, int mode, double t) {
    bool active = false;
    for (const auto& w : r.windows) {
      if (w.estimate.t_end > t + 1e-9) break;
      active = w.diagnosis.mode_active[mode];
    }
    return active;
  }
  static double FirstActive(const DiagnosisResult& r, int mode, double after) {
    for (const auto& w : r.windows) {
      if (w.estimate.t_end >= after && w.diagnosis.mode_active[mode]) return w.estimate.t_end;
    }
    return INFINITY;
  }

  static std::string* dir_;
};

std::string* DiagnosisReference::dir_ = nullptr;

TEST_F(DiagnosisReference, CalibrationFitsHealthyRuns) {
  const Calibration cal = CalibrationFromJson(ReadJsonFile(*dir_ + "/cal.json"), "cal");
  // The simulator's torque constant is 2 ke = 0.5 N*m/A and its combined gearbox x screw
  // efficiencies 0.95 * 0.90 = 0.855 (driving) and 0.95 * 0.80 = 0.76 (back-driving).
  EXPECT_NEAR(cal.model.torque_constant, 0.5, 0.015);
  EXPECT_NEAR(cal.model.efficiency_drive, 0.855, 0.02);
  EXPECT_NEAR(cal.model.efficiency_back, 0.76, 0.02);
  // Kinematics: lead / (2 pi N) = 0.005 / (6 pi) m/rad.
  EXPECT_NEAR(cal.model.Scale(), 0.005 / (6.0 * M_PI), 1e-6);
  EXPECT_GT(cal.fit.r2_torque, 0.99);
  EXPECT_GT(cal.fit.r2_power, 0.99);
}

TEST_F(DiagnosisReference, WindingShortMildThenDeterioratingIsTracked) {
  const DiagnosisResult r = Diagnose("winding-short.yaml", "ws");
  // Mild (truth 0.1 from 4 s to 12 s): tracked within 10% of full scale (FS = 1), detected
  // within 1 s of onset, while position tracking is unaffected (checked by the simulator's
  // own tests; here the window estimator is not flagged for current limiting).
  EXPECT_NEAR(Median(r, kModeWindingShort, 5.0, 12.0), 0.1, 0.03);
  EXPECT_LE(FirstActive(r, kModeWindingShort, 4.0), 5.0 + 1e-9);
  // Severe (truth 0.8 from 24 s to 28 s, the drive enters current limiting): within 5% FS.
  EXPECT_NEAR(Median(r, kModeWindingShort, 24.0, 28.0), 0.8, 0.05);
  int limited = 0;
  for (const auto& w : r.windows) {
    if (w.estimate.t_start >= 20.0 && w.estimate.t_end <= 32.0 &&
        (w.estimate.flags & kFlagCurrentLimited)) {
      ++limited;
    }
  }
  EXPECT_GT(limited, 3) << "current-limited windows are flagged";
  // Recovered (healthy after 36 s): back near nominal and the alarm cleared.
  EXPECT_NEAR(Median(r, kModeWindingShort, 37.0, 40.0), 0.0, 0.03);
  EXPECT_FALSE(ActiveAt(r, kModeWindingShort, 40.0));
  // Not mistaken for the other modes while mild.
  EXPECT_FALSE(ActiveAt(r, kModeBearingWear, 10.0));
  EXPECT_FALSE(ActiveAt(r, kModePositionSensor, 10.0));
}

TEST_F(DiagnosisReference, BearingWearLevelsAreTracked) {
  const DiagnosisResult r = Diagnose("bearing-wear.yaml", "bw");
  const double levels[4] = {0.02, 0.05, 0.10, 0.15};
  for (int k = 0; k < 4; ++k) {
    const double t0 = 4.0 + 8.0 * k;
    int n = 0;
    // Within 5% of full scale (FS = 0.2 of torque capacity), 0.5 s margin after each step.
    EXPECT_NEAR(Median(r, kModeBearingWear, t0 + 0.5, t0 + 8.0, &n), levels[k], 0.01)
        << "level " << levels[k];
    EXPECT_GT(n, 10);
    EXPECT_NEAR(Median(r, kModeWindingShort, t0 + 0.5, t0 + 8.0), 0.0, 0.05);
  }
  EXPECT_LE(FirstActive(r, kModeBearingWear, 4.0), 5.0 + 1e-9);
  EXPECT_FALSE(ActiveAt(r, kModeWindingShort, 30.0));
}

TEST_F(DiagnosisReference, SimultaneousFaultsAreSeparated) {
  const DiagnosisResult r = Diagnose("combined.yaml", "cb");
  // Winding short alone (5-10 s): only its estimate moves.
  EXPECT_NEAR(Median(r, kModeWindingShort, 5.5, 10.0), 0.3, 0.05);
  EXPECT_NEAR(Median(r, kModeBearingWear, 5.5, 10.0), 0.0, 0.01);
  EXPECT_NEAR(Median(r, kModePositionSensor, 5.5, 10.0), 0.0, 2e-4);
  // All three (15-20 s): each tracks its own fault.
  EXPECT_NEAR(Median(r, kModeWindingShort, 15.5, 20.0), 0.3, 0.05);
  EXPECT_NEAR(Median(r, kModeBearingWear, 15.5, 20.0), 0.06, 0.01);
  EXPECT_NEAR(Median(r, kModePositionSensor, 15.5, 20.0), 0.001, 2e-4);
  EXPECT_TRUE(ActiveAt(r, kModeWindingShort, 19.5));
  EXPECT_TRUE(ActiveAt(r, kModeBearingWear, 19.5));
  EXPECT_TRUE(ActiveAt(r, kModePositionSensor, 19.5));
  // Bearing wear alone (26-30 s) and healthy (31-35 s).
  EXPECT_NEAR(Median(r, kModeWindingShort, 26.0, 30.0), 0.0, 0.05);
  EXPECT_NEAR(Median(r, kModeBearingWear, 26.0, 30.0), 0.06, 0.01);
  EXPECT_NEAR(Median(r, kModePositionSensor, 26.0, 30.0), 0.0, 2e-4);
  EXPECT_TRUE(ActiveAt(r, kModeBearingWear, 29.5));
  EXPECT_FALSE(ActiveAt(r, kModeWindingShort, 29.5));
  EXPECT_FALSE(ActiveAt(r, kModePositionSensor, 29.5));
  EXPECT_FALSE(ActiveAt(r, kModeBearingWear, 35.0));
}

TEST_F(DiagnosisReference, HealthyRunsWithNoiseAndDispersionRaiseNoAlarm) {
  // Four further healthy runs (other noise seeds, +-5% resistance, +-10% Coulomb friction,
  // 0.5% screw efficiency): with a target of 0.1 false alarms per hour, the expected count in
  // 80 s is 0.002, so any alarm here is a defect. (The rate itself is measured over 10 h with
  // `emaphm diagnose evaluate --scenario`, docs/diagnosis.md.)
  const std::vector<std::vector<std::string>> sets = {
      {"seed=3"},
      {"seed=4", "test.motor.resistance=1.26", "test.bearing.coulomb=0.022"},
      {"seed=5", "test.motor.resistance=1.14", "test.bearing.coulomb=0.018"},
      {"seed=6", "test.screw.efficiency_forward=0.9045"}};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const DiagnosisResult r = Diagnose("healthy.yaml", "hx" + std::to_string(k), sets[k]);
    EXPECT_TRUE(r.events.empty()) << "run " << k << ": " << r.events.size() << " alarm(s), first "
                                  << (r.events.empty() ? "" : ModeName(r.events[0].mode));
    int identifiable = 0;
    for (const auto& w : r.windows) identifiable += w.estimate.electrical_identifiable ? 1 : 0;
    EXPECT_GT(identifiable, static_cast<int>(r.windows.size()) / 2);
  }
}

}  // namespace
}  // namespace emaphm::diagnosis
