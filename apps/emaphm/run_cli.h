#pragma once
// The CLI's in-process entry point, without the CLI11 headers: main() calls it, and so do the
// integration tests and benchmarks (tests/integration/cli_harness.h), which then compile
// without parsing CLI11.

#include <string>
#include <vector>

namespace emaphm::cli {

/// Runs the CLI on argv (argv[0] is the program name). Returns the process exit code: 0 ok,
/// 1 runtime failure, 2 bad input.
int RunCli(int argc, const char* const* argv);

/// RunCli on {"emaphm", args...}.
int RunCliArgs(const std::vector<std::string>& args);

}  // namespace emaphm::cli
