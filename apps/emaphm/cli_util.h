#pragma once
// Small helpers shared by the command files: terminal detection and a progress line.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "emaphm/core/file_kind.h"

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

/// After CLI11 rejected argv: names the first unknown command or option, with the closest
/// valid one ("unknown command 'simulat' for 'emaphm' (did you mean 'simulate'?)"), or the
/// missing command of a command group with its choices. nullopt when argv has neither.
[[nodiscard]] std::optional<std::string> DescribeUsageError(const CLI::App& app, int argc,
                                                            const char* const* argv);

/// Throws InputError "<path>: is <kind>; expected <what>" when `path` is a directory or
/// recognisably a file of another kind than `expected` (an HDF5 file given as a scenario). A
/// missing path or one of unknown kind passes (the reader reports it).
void RequireFileKind(const std::string& path, FileKind expected, const std::string& what);

/// "170.3 MB", "12.0 kB", "512 B" (powers of 1000).
[[nodiscard]] std::string FormatBytes(std::uintmax_t bytes);

/// Throws InputError when `output` (given as `option`, e.g. "-o") names the same file as one of
/// `inputs` (same path, or the same existing file through another path): writing it would
/// destroy the input the command is reading.
void RefuseToOverwriteInput(const std::string& option, const std::string& output,
                            const std::vector<std::string>& inputs);

}  // namespace emaphm::cli
