// emaphm report end to end on real outputs of simulate, diagnose and design: sections
// recognised and paired, byte-identical reruns, size bound, bad input -> exit 2 and no report,
// SVG export.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_cli.h"

namespace emaphm::cli {
namespace {

namespace fs = std::filesystem;

int RunArgs(const std::vector<std::string>& args) { return cli::RunCliArgs(args); }

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Outputs written once for the whole suite: an 8 s winding-short run, its diagnosis, a design
// analysis.
class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("emaphm_report_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string ex = std::string(EMAPHM_SOURCE_DIR) + "/examples";
    testing::internal::CaptureStdout();
    ASSERT_EQ(RunArgs({"simulate", ex + "/diagnosis/scenarios/winding-short.yaml", "-q", "-o",
                       P("ws.h5"), "--set", "duration=8", "--summary-json", P("ws.json")}),
              0);
    ASSERT_EQ(RunArgs({"diagnose", "run", ex + "/diagnosis/landing-gear.yaml", P("ws.h5"), "-o",
                       P("diag.h5"), "--summary-json", P("diag.json")}),
              0);
    ASSERT_EQ(RunArgs({"design", "analyze", ex + "/models/ema-generic.yaml", "-f", "json", "-o",
                       P("design.json")}),
              0);
    testing::internal::GetCapturedStdout();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string P(const std::string& name) { return (dir_ / name).string(); }
  static std::vector<std::string> Inputs() {
    return {P("design.json"), P("ws.h5"), P("ws.json"), P("diag.h5"), P("diag.json")};
  }
  static int Report(std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = {"report", "-q", "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    testing::internal::CaptureStdout();
    const int code = RunArgs(args);
    testing::internal::GetCapturedStdout();
    return code;
  }
  static fs::path dir_;
};
fs::path ReportCli::dir_;

TEST_F(ReportCli, RecognisesEveryOutputAndPairsTheDiagnosisWithItsSummaryAndTruth) {
  ASSERT_EQ(Report(Inputs(), P("a.html")), 0);
  const std::string html = Slurp(P("a.html"));
  EXPECT_EQ(Count(html, "data-kind=\"design\""), 1);
  EXPECT_EQ(Count(html, "data-kind=\"simulation\""), 1);
  EXPECT_EQ(Count(html, "data-kind=\"simulation-summary\""), 1);
  EXPECT_EQ(Count(html, "data-kind=\"diagnosis\""), 1);  // output + summary: one section
  EXPECT_NE(html.find("ws.h5 (truth)"), std::string::npos);
  // design 5 + simulation 2 + diagnosis 3 figures, each a chart element and a spec.
  EXPECT_NE(html.find("<meta name=\"emaphm-figures\" content=\"10\">"), std::string::npos);
  EXPECT_EQ(Count(html, "<div class=\"chart\""), 10);
  EXPECT_LT(html.size(), 3u * 1024 * 1024);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"));  // only XML namespaces
}

TEST_F(ReportCli, SameInputsGiveByteIdenticalHtml) {
  ASSERT_EQ(Report(Inputs(), P("b1.html")), 0);
  ASSERT_EQ(Report(Inputs(), P("b2.html")), 0);
  EXPECT_EQ(Slurp(P("b1.html")), Slurp(P("b2.html")));
}

TEST_F(ReportCli, UnrecognisedInputExitsTwoNamingItAndWritesNoReport) {
  const std::string scenario =
      std::string(EMAPHM_SOURCE_DIR) + "/examples/diagnosis/scenarios/winding-short.yaml";
  std::ofstream(P("keep.html")) << "previous report";
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({P("design.json"), scenario}, P("keep.html")), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(scenario), std::string::npos) << err;
  EXPECT_EQ(Slurp(P("keep.html")), "previous report");  // untouched, no partial report
  EXPECT_FALSE(fs::exists(P("new.html")));
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({scenario}, P("new.html")), 2);
  testing::internal::GetCapturedStderr();
  EXPECT_FALSE(fs::exists(P("new.html")));
}

TEST_F(ReportCli, MalformedJsonExitsTwoWithLineAndColumn) {
  std::ofstream(P("broken.json")) << "{\"schema\": \"emaphm.design.analysis/1\",\n\"x\": }\n";
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({P("broken.json")}, P("broken.html")), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(P("broken.json") + ":2:"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(P("broken.html")));
}

TEST_F(ReportCli, FiguresAreWrittenAsSvgWhenNodeIsAvailable) {
  const bool node = std::system("command -v node > /dev/null 2>&1") == 0;
  testing::internal::CaptureStderr();
  ASSERT_EQ(Report({P("design.json"), "--figures", P("svg")}, P("svg.html")), 0);
  const std::string err = testing::internal::GetCapturedStderr();
  if (!node) {
    EXPECT_NE(err.find("SVG figure(s) skipped"), std::string::npos) << err;
    GTEST_SKIP() << "node not on PATH";
  }
  int n = 0;
  for (const auto& e : fs::directory_iterator(P("svg"))) {
    ++n;
    EXPECT_EQ(Slurp(e.path()).rfind("<svg", 0), 0u) << e.path();
  }
  EXPECT_EQ(n, 5);
  EXPECT_TRUE(fs::exists(P("svg") + "/01-design-criticality-matrix.svg"));
}

// The twin's check and overlays on the Cranfield data (about 1 s): one "Rig twin" section with
// the check's ratio figure, the drift figure and one overlay per condition; the overlay file
// holds the recorded cycles as recorded (first sample of normal.csv: error 0.82304 mm).
TEST_F(ReportCli, TwinCheckAndOverlaysMakeOneRigTwinSection) {
  const std::string rig = std::string(EMAPHM_SOURCE_DIR) + "/examples/twin/cranfield-rig-tuned.yaml";
  const std::string data = EMAPHM_SHARED_DIR "/data/cranfield-linear-actuator";
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunArgs({"twin", "check", rig, "--data", data, "--json", P("twin-check.json")}), 0);
  ASSERT_EQ(RunArgs({"twin", "figures", rig, "--data", data, "--conditions", "normal,spalling8",
                     "--json", P("twin-overlay.json")}),
            0);
  testing::internal::GetCapturedStdout();
  std::ifstream in(P("twin-overlay.json"));
  const auto overlay = nlohmann::json::parse(in);
  EXPECT_EQ(overlay["schema"], "emaphm.twin.overlay/1");
  ASSERT_EQ(overlay["conditions"].size(), 2u);
  const auto& normal = overlay["conditions"][0];
  EXPECT_EQ(normal["time_s"].size(), 324u);
  ASSERT_FALSE(normal["recorded"].empty());
  EXPECT_EQ(normal["recorded"][0]["position_error_m"][0].get<double>(), 0.00082304);
  ASSERT_EQ(Report({P("twin-check.json"), P("twin-overlay.json")}, P("twin.html")), 0);
  const std::string html = Slurp(P("twin.html"));
  EXPECT_EQ(Count(html, "data-kind=\"twin\""), 1);
  EXPECT_NE(html.find("<meta name=\"emaphm-figures\" content=\"4\">"), std::string::npos);
  // Neither -o nor --json: bad input.
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunArgs({"twin", "figures", rig, "--data", data}), 2);
  testing::internal::GetCapturedStderr();
}

TEST_F(ReportCli, MalformedTwinOverlayExitsTwoNamingTheKey) {
  std::ofstream(P("overlay-bad.json"))
      << R"({"schema": "emaphm.twin.overlay/1", "rig": "r.yaml", "conditions": [)"
      << R"({"condition": "normal", "time_s": [0, 0.04], "recorded": [],)"
      << R"( "twin": {"position_error_m": [0, 0], "current_A": [0.4, 0.4]}}]})";
  testing::internal::CaptureStderr();
  EXPECT_EQ(Report({P("overlay-bad.json")}, P("overlay-bad.html")), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(P("overlay-bad.json")), std::string::npos) << err;
  EXPECT_NE(err.find("conditions[0].recorded"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(P("overlay-bad.html")));
}

}  // namespace
}  // namespace emaphm::cli
