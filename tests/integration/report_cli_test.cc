// emaphm report end to end on real outputs of simulate, diagnose and design: sections
// recognised and paired, byte-identical reruns, size bound, bad input -> exit 2 and no report,
// SVG export.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace emaphm::cli
