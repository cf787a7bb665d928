#pragma once
// Runs `emaphm ARGS...` in-process for the integration tests, optionally capturing what it
// prints (GoogleTest's stdout/stderr capture).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_cli.h"

namespace emaphm::test {

struct CliResult {
  int code = 0;     ///< exit code
  std::string out;  ///< what went to stdout
  std::string err;  ///< what went to stderr
};

inline CliResult RunCliCaptured(const std::vector<std::string>& args) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  CliResult r;
  r.code = cli::RunCliArgs(args);
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

}  // namespace emaphm::test
