#include "cli_util.h"

#include <unistd.h>

namespace emaphm::cli {

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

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
