// The rig twin section against hand-worked numbers: the check's ratios and the 2x target, the
// drift about the training mean and its trend, the overlay band; bad input names file and key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/report/report.h"

namespace emaphm::report {
namespace {

namespace fs = std::filesystem;

class TwinSection : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("emaphm-twin-section-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const nlohmann::json& j) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << j.dump(1);
    return p;
  }
  fs::path dir_;
};

nlohmann::json Spec(const Report& r, const std::string& name_part) {
  for (const auto& f : r.figures) {
    if (f.name.find(name_part) != std::string::npos) return nlohmann::json::parse(f.vega_lite);
  }
  ADD_FAILURE() << "no figure " << name_part;
  return {};
}

// Two cells: 20 kgf extension, position error 0.3 / 0.2 mm (ratio 1.5), current 0.1 / 0.04 A
// (ratio 2.5, above the 2x target); 40 kgf dwell 0.1 / 0.1 mm (1.0) and 0.05 / 0.05 A (1.0).
// Drift at +20 kgf extension: run means 1.0, 1.2 (training runs 1, 2) and 1.4 (test run 3);
// training mean 1.1 at run 1.5, slope 0.2 A/run as the file says.
nlohmann::json Check(const std::string& rig = "rig-tuned.yaml") {
  return {{"schema", "emaphm.twin.tuning/1"},
          {"rig", rig},
          {"train_runs", {1, 2}},
          {"check_runs", {3}},
          {"check",
           {{{"load_N", 196.133},
             {"movement", "extension"},
             {"cycles", 5},
             {"position_error_m", {{"twin_rms", 3e-4}, {"scatter_rms", 2e-4}}},
             {"current_A", {{"twin_rms", 0.1}, {"scatter_rms", 0.04}}}},
            {{"load_N", 392.266},
             {"movement", "dwell"},
             {"cycles", 5},
             {"position_error_m", {{"twin_rms", 1e-4}, {"scatter_rms", 1e-4}}},
             {"current_A", {{"twin_rms", 0.05}, {"scatter_rms", 0.05}}}}}},
          {"drift",
           {{{"load_n", 196.133},
             {"feature", "baseline.extension.current.steady"},
             {"runs", {1, 2, 3}},
             {"run_means", {1.0, 1.2, 1.4}},
             {"slope_per_run", 0.2},
             {"slope_se", 0.0},
             {"test_rms_about_mean", 0.3},
             {"test_rms_about_trend", 0.0}}}}};
}

// One condition, three samples, two recorded cycles: position errors (1, 2, 3) and (3, 2, 1) mm,
// currents (0.5, 0.6, 0.7) and (0.7, 0.6, 0.5) A; the twin 2 mm and 0.7 A throughout.
// Band: e in [1, 3], [2, 2], [1, 3] mm, mean 2 mm; i mean 0.6 A. Twin - mean: e 0, i 0.1 A.
nlohmann::json Overlay(const std::string& rig = "rig-tuned.yaml") {
  return {
      {"schema", "emaphm.twin.overlay/1"},
      {"rig", rig},
      {"load_kgf", 20},
      {"conditions",
       {{{"condition", "backlash2"},
         {"time_s", {0.0, 0.04, 0.08}},
         {"twin", {{"position_error_m", {2e-3, 2e-3, 2e-3}}, {"current_A", {0.7, 0.7, 0.7}}}},
         {"recorded",
          {{{"run", 1}, {"position_error_m", {1e-3, 2e-3, 3e-3}}, {"current_A", {0.5, 0.6, 0.7}}},
           {{"run", 2},
            {"position_error_m", {3e-3, 2e-3, 1e-3}},
            {"current_A", {0.7, 0.6, 0.5}}}}}}}}};
}

TEST_F(TwinSection, CheckRatiosDriftAndOverlayFromTheInputNumbers) {
  const Report r =
      BuildReport({Write("check.json", Check()), Write("overlay.json", Overlay())}, {});
  ASSERT_EQ(r.figures.size(), 3u);  // ratios, drift, one overlay: one section
  EXPECT_EQ(r.html.find("No overlay"), std::string::npos);
  // The current's 2.5 fails the 2x target; the position error's 1.5 meets it.
  ASSERT_EQ(r.failing.size(), 1u);
  EXPECT_NE(r.failing[0].find("current: largest RMS ratio twin / scatter = 2.5 (20 kgf "
                              "extension; 1 of 2 cells within)"),
            std::string::npos)
      << r.failing[0];
  EXPECT_NE(r.html.find("<td>2.5 (&gt; 2)</td>"), std::string::npos);  // marked in the table
  EXPECT_NE(r.html.find("<td>0.3</td><td>0.2</td><td>1.5</td>"), std::string::npos);
  const auto ratios = Spec(r, "check-ratio")["layer"];
  const auto& bars = ratios[0]["data"]["values"];
  ASSERT_EQ(bars.size(), 4u);
  EXPECT_EQ(bars[0]["cell"], "20 kgf extension");
  EXPECT_DOUBLE_EQ(bars[0]["ratio"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(bars[1]["ratio"].get<double>(), 2.5);
  EXPECT_EQ(bars[2]["cell"], "40 kgf dwell");
  EXPECT_EQ(ratios[1]["data"]["values"][0]["target"], 2.0);
  // Drift: deviations from the training mean 1.1 A: -100, +100, +300 mA; the trend
  // 0.2 A/run through run 1.5: -100, +100, +300 mA (the test run on the trend).
  const auto drift = Spec(r, "drift")["layer"];
  const auto& trend = drift[0]["data"]["values"];
  const auto& pts = drift[1]["data"]["values"];
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR(pts[0]["dev"].get<double>(), -100.0, 1e-9);
  EXPECT_NEAR(pts[2]["dev"].get<double>(), 300.0, 1e-9);
  EXPECT_EQ(pts[2]["set"], "test");
  EXPECT_NEAR(trend[2]["dev"].get<double>(), 300.0, 1e-9);
  EXPECT_NEAR(trend[0]["dev"].get<double>(), -100.0, 1e-9);
  // Overlay band and mean in mm and A, the twin on top.
  const auto ov = Spec(r, "overlay-backlash2");
  const auto& rows = ov["data"]["values"];
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[0]["e_lo"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(rows[0]["e_hi"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(rows[1]["e_lo"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(rows[2]["e_mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(rows[1]["i_mean"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(rows[1]["i_twin"].get<double>(), 0.7);
  EXPECT_EQ(ov["vconcat"].size(), 2u);
  EXPECT_NE(r.html.find("backlash2 at 20 kgf: 2 recorded cycles and the twin"), std::string::npos);
  // Twin - recorded mean: position error 0 (RMS), current 0.1 A (RMS and mean).
  EXPECT_NE(r.html.find("<td>backlash2</td><td>2</td><td>0</td><td>0.1</td><td>0.1</td>"),
            std::string::npos);
}

TEST_F(TwinSection, OverlayAloneIsASectionThatSaysTheCheckIsMissing) {
  const Report r = BuildReport({Write("o.json", Overlay())}, {});
  ASSERT_EQ(r.figures.size(), 1u);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("no twin check"), std::string::npos) << r.notes[0];
  // A check of another rig does not take it: two sections, each saying what it lacks.
  const Report two =
      BuildReport({Write("c.json", Check("other.yaml")), Write("o2.json", Overlay())}, {});
  EXPECT_EQ(two.figures.size(), 3u);
  EXPECT_EQ(two.notes.size(), 2u);
}

void ExpectBadInput(const std::string& path, const std::string& key) {
  try {
    (void)BuildReport({path}, {});
    FAIL() << "expected InputError for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.mark().file, path);
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST_F(TwinSection, MalformedFilesNameTheFileAndTheKey) {
  nlohmann::json short_trace = Overlay();
  short_trace["conditions"][0]["recorded"][1]["current_A"] = {0.7, 0.6};
  ExpectBadInput(Write("a.json", short_trace), "conditions[0].recorded[1].current_A");
  nlohmann::json no_twin = Overlay();
  no_twin["conditions"][0].erase("twin");
  ExpectBadInput(Write("b.json", no_twin), "conditions[0].twin.position_error_m");
  nlohmann::json text = Overlay();
  text["conditions"][0]["time_s"][1] = "x";
  ExpectBadInput(Write("c.json", text), "conditions[0].time_s");
  nlohmann::json future = Overlay();
  future["schema"] = "emaphm.twin.overlay/2";
  ExpectBadInput(Write("d.json", future), "schema");
  nlohmann::json no_check = Check();
  no_check.erase("check");
  ExpectBadInput(Write("e.json", no_check), "check");
}

}  // namespace
}  // namespace emaphm::report
