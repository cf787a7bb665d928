// `emaphm codegen monitor` (issue 16): deterministic bytes, the baked constants round-trip, and
// bad input (a config without a recursive form, an unwritable output directory) exits 2 naming
// the key and leaves nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/codegen/monitor_codegen.h"

namespace emaphm::codegen {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = EMAPHM_SOURCE_DIR;
const std::string kConfig = kSrc + "/examples/diagnosis/landing-gear.yaml";

struct CliResult {
  int code;
  std::string err;
};

CliResult Cli(std::vector<std::string> args) {
  args.insert(args.begin(), "emaphm");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  ::testing::internal::CaptureStderr();
  const int code = cli::RunCli(static_cast<int>(argv.size()), argv.data());
  return {code, ::testing::internal::GetCapturedStderr()};
}

std::string Read(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class CodegenCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("emaphm_codegen_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_ / "ro", fs::perms::owner_all, ec);
    fs::remove_all(dir_);
  }
  // A copy of the bundled config (with its calibration beside it) with `from` replaced by `to`.
  std::string EditedConfig(const std::string& from, const std::string& to) {
    std::string text = Read(kConfig);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    fs::copy_file(kSrc + "/examples/diagnosis/landing-gear.calibration.json",
                  dir_ / "landing-gear.calibration.json", fs::copy_options::overwrite_existing);
    std::ofstream(dir_ / "edited.yaml") << text;
    return (dir_ / "edited.yaml").string();
  }
  fs::path dir_;
};

TEST_F(CodegenCli, SameConfigGivesTheSameBytes) {
  ASSERT_EQ(Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "a").string()}).code, 0);
  ASSERT_EQ(Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "b").string()}).code, 0);
  // Into an existing directory too.
  ASSERT_EQ(Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "b").string()}).code, 0);
  for (const char* f : {"monitor.h", "monitor.c"}) {
    const std::string a = Read(dir_ / "a" / f);
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_EQ(a, Read(dir_ / "b" / f)) << f;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 2);
}

TEST_F(CodegenCli, OnlyTheAllowedHeadersAndNoHeapOrIo) {
  ASSERT_EQ(Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "g").string()}).code, 0);
  const std::string text = Read(dir_ / "g" / "monitor.c") + Read(dir_ / "g" / "monitor.h");
  // Every #include line (std::regex is avoided: GCC 12's -Wmaybe-uninitialized misfires in it
  // under the sanitizers).
  int includes = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t at = line.find("#include");
    if (at == std::string::npos || line.find_first_not_of(" \t") != at) continue;
    const std::size_t open = line.find_first_of("<\"", at);
    const std::size_t close = line.find_first_of(">\"", open + 1);
    ASSERT_TRUE(open != std::string::npos && close != std::string::npos) << line;
    const std::string h = line.substr(open + 1, close - open - 1);
    EXPECT_TRUE(h == "math.h" || h == "stdint.h" || h == "stddef.h" || h == "monitor.h") << h;
    ++includes;
  }
  EXPECT_GE(includes, 4);  // monitor.h: stddef, stdint; monitor.c: math, monitor.h
  for (const char* banned : {"malloc", "calloc", "free(", "printf", "FILE", "static double em_k"}) {
    EXPECT_EQ(text.find(banned), std::string::npos) << banned;
  }
}

TEST_F(CodegenCli, ConstantsRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 0.0, 1.0}) {
    const std::string s = CDouble(v);
    const std::string num = s.front() == '(' ? s.substr(1, s.size() - 2) : s;
    EXPECT_EQ(std::strtod(num.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(CDouble(2.0), "2.0");
  EXPECT_EQ(CDouble(-0.5), "(-0.5)");
  EXPECT_EQ(CDouble(0.1), "0.10000000000000001");
}

TEST_F(CodegenCli, NoRecursiveFormExitsTwoNamingTheKey) {
  const std::string cfg =
      EditedConfig("recursive:\n  enabled: true", "recursive:\n  enabled: false");
  const CliResult r = Cli({"codegen", "monitor", cfg, "-o", (dir_ / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("edited.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("recursive.enabled"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CodegenCli, WindowNotAWholeNumberOfStepsExitsTwo) {
  const std::string cfg = EditedConfig("step: 0.25 ", "step: 0.3 ");
  const CliResult r = Cli({"codegen", "monitor", cfg, "-o", (dir_ / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("window.step"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CodegenCli, UnwritableOutputExitsTwoAndLeavesNothing) {
  if (::geteuid() == 0) {
    // root writes through permissions: an output below a regular file cannot be created.
    std::ofstream(dir_ / "file") << "x";
    const CliResult r =
        Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "file" / "out").string()});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("-o"), std::string::npos) << r.err;
  } else {
    fs::create_directories(dir_ / "ro");
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const CliResult r = Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "ro" / "out").string()});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("-o"), std::string::npos) << r.err;
  }
  // An existing regular file as the output: refused, unchanged.
  std::ofstream(dir_ / "plain") << "keep";
  const CliResult r = Cli({"codegen", "monitor", kConfig, "-o", (dir_ / "plain").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(Read(dir_ / "plain"), "keep");
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace emaphm::codegen
