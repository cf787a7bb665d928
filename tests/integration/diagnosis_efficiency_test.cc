// A unit whose screw driving efficiency is low (the -1.6 % draw that raised the false winding
// alarms of the 10-hour campaign, docs/diagnosis.md section 9) on the full simulator: the
// quadrant tracker (efficiency_tracker.h) measures its efficiency, no winding-short alarm is
// raised, kappa stays where a nominal unit's is, a moderate winding short on the same unit is
// still detected and sized within 5 % of full scale; and the window sigma of kappa is honest
// (normalised error of roughly unit spread on runs that were not used for calibration).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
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
const std::string kHealthy = kSrc + "/examples/diagnosis/scenarios/healthy.yaml";
constexpr double kLowEfficiency = 0.8857;  // screw forward efficiency, nominal 0.90 (-1.6 %)
constexpr double kDuration = 50.0;         // s
constexpr double kShortOnset = 30.0;       // s

int Cli(const std::vector<std::string>& args) { return cli::RunCliArgs(args); }

class DiagnosisEfficiency : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(
        (fs::temp_directory_path() / ("emaphm_diag_eff_" + std::to_string(::getpid()))).string());
    fs::create_directories(*dir_);
    for (int seed : {1, 2}) {
      ASSERT_EQ(Cli({"simulate", kHealthy, "-o", Path("h" + std::to_string(seed)), "--set",
                     "seed=" + std::to_string(seed)}),
                0);
    }
    ASSERT_EQ(
        Cli({"diagnose", "calibrate", kConfig, Path("h1"), Path("h2"), "-o", *dir_ + "/cal.json"}),
        0);
    // The healthy scenario plus a moderate winding short (30 % of phase a's turns) at 30 s.
    std::ifstream in(kHealthy);
    std::stringstream text;
    text << in.rdbuf() << "faults:\n  - preset: winding-short\n    phase: a\n    severity: 0.3\n"
         << "    profile: {shape: step, start: " << kShortOnset << ", end: 1000}\n";
    std::ofstream(*dir_ + "/short.yaml") << text.str();
    const std::string dur = "duration=" + std::to_string(kDuration);
    const std::string low = "test.screw.efficiency_forward=" + std::to_string(kLowEfficiency);
    ASSERT_EQ(Cli({"simulate", kHealthy, "-o", Path("nominal"), "--set", "seed=21", "--set", dur}),
              0);
    ASSERT_EQ(Cli({"simulate", kHealthy, "-o", Path("low"), "--set", "seed=21", "--set", dur,
                   "--set", low}),
              0);
    ASSERT_EQ(Cli({"simulate", *dir_ + "/short.yaml", "-o", Path("low_short"), "--set", "seed=22",
                   "--set", dur, "--set", low}),
              0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Path(const std::string& stem) { return *dir_ + "/" + stem + ".h5"; }

  static DiagnosisResult Run(const std::string& stem, bool tracking = true) {
    DiagnosisConfig cfg = LoadDiagnosisConfig(kConfig);
    if (!tracking) cfg.options.efficiency_tracking.time_constant = 0.0;
    const Calibration cal = CalibrationFromJson(ReadJsonFile(*dir_ + "/cal.json"), "cal");
    const SampleData d = ExtractSamples(io::ReadTimeSeriesHdf5(Path(stem)), cfg.options.signals,
                                        cfg.options.extract);
    return Diagnose(d, cal, cfg.options);
  }

  // Mean kappa over identifiable windows starting in [t0, t1).
  static double MeanKappa(const DiagnosisResult& r, double t0, double t1) {
    double s = 0.0;
    int n = 0;
    for (const auto& w : r.windows) {
      if (w.estimate.t_start >= t0 && w.estimate.t_start < t1 &&
          w.estimate.electrical_identifiable) {
        s += w.estimate.value[kKappa];
        ++n;
      }
    }
    EXPECT_GT(n, 20);
    return n > 0 ? s / n : NAN;
  }

  static int WindingEvents(const DiagnosisResult& r) {
    return static_cast<int>(std::count_if(r.events.begin(), r.events.end(), [](const auto& e) {
      return e.mode == kModeWindingShort;
    }));
  }

  static std::string* dir_;
};

std::string* DiagnosisEfficiency::dir_ = nullptr;

TEST_F(DiagnosisEfficiency, LowForwardEfficiencyUnitRaisesNoWindingAlarm) {
  const DiagnosisResult nom = Run("nominal");
  const DiagnosisResult low = Run("low");
  EXPECT_EQ(WindingEvents(nom), 0);
  EXPECT_EQ(WindingEvents(low), 0);
  // The tracker sees the unit's efficiency: -1.6 % relative to the nominal unit (same seed).
  const double eta_nom = nom.windows.back().estimate.efficiency_prior;
  const double eta_low = low.windows.back().estimate.efficiency_prior;
  EXPECT_GT(nom.windows.back().estimate.efficiency_prior_sigma, 0.0) << "tracker identified";
  ::testing::Test::RecordProperty("eta_ratio", std::to_string(eta_low / eta_nom));
  EXPECT_NEAR(eta_low / eta_nom, kLowEfficiency / 0.9, 0.004);
  // ... so kappa of the low-efficiency unit stays where the nominal unit's is.
  const double dk = MeanKappa(low, 25.0, kDuration) - MeanKappa(nom, 25.0, kDuration);
  ::testing::Test::RecordProperty("dkappa_tracked", std::to_string(dk));
  EXPECT_LT(std::abs(dk), 0.003) << dk;
}

TEST_F(DiagnosisEfficiency, WithEfficiencyHeldAtCalibrationTheUnitLooksShorted) {
  // The confusion the tracker removes (keeps the test above able to fail): eta_d held at the
  // calibrated value turns the extra driving current into a torque-constant loss.
  const double dk = MeanKappa(Run("low", false), 25.0, kDuration) -
                    MeanKappa(Run("nominal", false), 25.0, kDuration);
  ::testing::Test::RecordProperty("dkappa_held", std::to_string(dk));
  EXPECT_LT(dk, -0.006);
}

TEST_F(DiagnosisEfficiency, WindingShortOnLowEfficiencyUnitIsDetectedAndSized) {
  const DiagnosisResult r = Run("low_short");
  double confirmed = INFINITY;
  for (const auto& e : r.events) {
    if (e.mode == kModeWindingShort && e.confirmed_time >= kShortOnset) {
      confirmed = std::min(confirmed, e.confirmed_time);
    }
    if (e.mode == kModeWindingShort) {
      EXPECT_GE(e.first_exceed_time, kShortOnset) << "early alarm";
    }
  }
  // Confirmed 1.25 s after this onset (first exceeding window ends at 31.0 s, the next one
  // confirms), the same with the efficiency held at calibration: the window ending at 30.75 s
  // still sees mostly healthy bins and the one ending at 30.5 s moves in one direction only
  // (not identifiable). The delay depends on the onset's phase against the 0.25 s window grid
  // and the motion; the bundled scenarios' onsets give <= 1.0 s (docs/diagnosis.md section 8).
  // The per-window significance gate (issue 13, docs/diagnosis.md section 4) held windows that
  // could not resolve the winding threshold, and this onset was confirmed at 2.75 s; since such
  // windows decide an exceedance significant in themselves, and kappa is unbiased on the light
  // phases (current-unit torque residual), it is 1.25 s again.
  ::testing::Test::RecordProperty("delay_s", std::to_string(confirmed - kShortOnset));
  EXPECT_LE(confirmed - kShortOnset, 1.25 + 1e-9);
  std::vector<double> sev;
  for (const auto& w : r.windows) {
    const double s = w.diagnosis.severity[kModeWindingShort];
    if (w.estimate.t_start >= kShortOnset + 0.1 && std::isfinite(s)) sev.push_back(s);
  }
  ASSERT_GT(sev.size(), 20u);
  std::nth_element(sev.begin(), sev.begin() + static_cast<std::ptrdiff_t>(sev.size() / 2),
                   sev.end());
  ::testing::Test::RecordProperty("severity_median", std::to_string(sev[sev.size() / 2]));
  EXPECT_NEAR(sev[sev.size() / 2], 0.3, 0.05);  // 5 % of full scale
}

TEST_F(DiagnosisEfficiency, KappaSigmaIsHonestOnHealthyRuns) {
  // Normalised error z = (kappa - 1) / sigma over the windows of runs not used for calibration.
  for (const char* stem : {"nominal", "low"}) {
    const DiagnosisResult r = Run(stem);
    double s = 0.0, s2 = 0.0;
    int n = 0;
    for (const auto& w : r.windows) {
      if (!w.estimate.electrical_identifiable) continue;
      const double z = (w.estimate.value[kKappa] - 1.0) / w.estimate.sigma[kKappa];
      s += z;
      s2 += z * z;
      ++n;
    }
    ASSERT_GT(n, 50);
    const double mean = s / n;
    const double sd = std::sqrt(std::max(s2 / n - mean * mean, 0.0));
    const double rms = std::sqrt(s2 / n);
    ::testing::Test::RecordProperty(std::string(stem) + "_z_sd", std::to_string(sd));
    ::testing::Test::RecordProperty(std::string(stem) + "_z_rms", std::to_string(rms));
    EXPECT_GT(sd, 0.5) << stem;   // not grossly conservative
    EXPECT_LT(sd, 1.5) << stem;   // not grossly optimistic (the white covariance gave ~2)
    EXPECT_LT(rms, 2.5) << stem;  // including the calibration's mean offset
  }
}

}  // namespace
}  // namespace emaphm::diagnosis
