#include "cli_util.h"

#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::cli {

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string TimeSeriesFormat(const std::string& path, const std::string& format,
                             const char* option) {
  if (!format.empty()) {
    if (format == "h5" || format == "hdf5") return "h5";
    if (format == "csv") return "csv";
    throw InputError(fmt::format("--format: unknown format '{}' (expected h5 or csv)", format));
  }
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "h5" || ext == "hdf5") return "h5";
  if (ext == "csv") return "csv";
  throw InputError(fmt::format(
      "{} {}: cannot tell the format from the extension (use .h5 or .csv, or --format)", option,
      path));
}

void RequireWritableDirectory(const std::string& path, const char* option) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(
        fmt::format("{} {}: directory '{}' does not exist", option, path, dir.string()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(
        fmt::format("{} {}: directory '{}' is not writable", option, path, dir.string()));
  }
}

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(StderrIsTerminal()) {}

Progress::~Progress() { Finish(); }

void Progress::Update(double fraction) {
  if (!enabled_ || finished_) return;
  const int percent = static_cast<int>(fraction * 100.0);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), percent);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (last_percent_ >= 0) std::fprintf(stderr, "\r%s done\n", label_.c_str());
}

}  // namespace emaphm::cli
