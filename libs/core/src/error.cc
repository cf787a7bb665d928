#include "emaphm/core/error.h"

#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

namespace emaphm {

std::string SourceMark::ToString() const {
  if (file.empty() && line <= 0) return {};
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += fmt::format(":{}", line);
    if (column > 0) out += fmt::format(":{}", column);
  }
  return out;
}

std::string FormatInputError(const SourceMark& mark, const std::string& key,
                             const std::string& message) {
  std::string out = mark.ToString();
  if (!out.empty()) out += ": ";
  if (!key.empty()) out += fmt::format("'{}': ", key);
  out += message;
  return out;
}

InputError::InputError(SourceMark mark, std::string key, std::string message)
    : std::runtime_error(FormatInputError(mark, key, message)),
      mark_(std::move(mark)),
      key_(std::move(key)),
      detail_(std::move(message)) {}

InputError::InputError(std::string message)
    : std::runtime_error(message), detail_(std::move(message)) {}

namespace internal {
void CheckFailed(const char* condition, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "emaphm: internal check failed at %s:%d: %s: %s\n", file, line, condition,
               message.c_str());
  std::fflush(stderr);
  std::abort();
}
}  // namespace internal

}  // namespace emaphm
