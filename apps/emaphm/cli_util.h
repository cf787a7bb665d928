#pragma once
// Small helpers shared by the command files: terminal detection and a progress line.

#include <cstdio>
#include <string>

namespace emaphm::cli {

/// True when stderr is an interactive terminal (progress is shown only then).
bool StderrIsTerminal();

/// "h5" or "csv" from --format (h5, hdf5, csv) or else from the extension of `path`; throws
/// InputError naming `option` otherwise.
std::string TimeSeriesFormat(const std::string& path, const std::string& format,
                             const char* option);

/// Throws InputError unless the directory of `path` exists and is writable (checked before
/// any work, so bad output paths fail fast with exit code 2).
void RequireWritableDirectory(const std::string& path, const char* option);

/// Progress line on stderr, redrawn in place; silent unless stderr is a terminal.
class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  /// fraction in [0, 1]; redraws at most every 1% to keep the cost negligible.
  void Update(double fraction);
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  int last_percent_ = -1;
  bool finished_ = false;
};

}  // namespace emaphm::cli
