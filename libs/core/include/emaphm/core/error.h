#pragma once
// Errors and diagnostics.
//
// Three kinds of failure, handled three ways (see docs/architecture.md):
//  * bad user input (files, options, data)  -> throw InputError naming file:line:column and key;
//    the CLI prints it and exits with code 2;
//  * broken internal invariants             -> EMAPHM_CHECK aborts with the source location;
//  * expected numerical failures            -> returned as a status in a summary struct.

#include <stdexcept>
#include <string>

namespace emaphm {

/// Where in a user file something was found. Line and column are 1-based; 0 means unknown.
struct SourceMark {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:column", "file:line", or "file", depending on what is known.
  [[nodiscard]] std::string ToString() const;
};

/// Bad user input. what() is "file:line:column: 'key': message" (parts that are unknown are
/// omitted), the form editors and CI logs recognise.
class InputError : public std::runtime_error {
 public:
  InputError(SourceMark mark, std::string key, std::string message);
  /// Input error that is not tied to a position in a file (e.g. a command-line option).
  explicit InputError(std::string message);

  [[nodiscard]] const SourceMark& mark() const { return mark_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  /// The message without location prefix.
  [[nodiscard]] const std::string& detail() const { return detail_; }

 private:
  SourceMark mark_;
  std::string key_;
  std::string detail_;
};

/// Formats the what() text of an InputError.
[[nodiscard]] std::string FormatInputError(const SourceMark& mark, const std::string& key,
                                           const std::string& message);

namespace internal {
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const std::string& message);
}  // namespace internal

}  // namespace emaphm

/// Always-on invariant check (also in Release builds). Aborts with location and message.
#define EMAPHM_CHECK(condition, message)                                              \
  do {                                                                                \
    if (!(condition)) [[unlikely]] {                                                  \
      ::emaphm::internal::CheckFailed(#condition, __FILE__, __LINE__, (message));     \
    }                                                                                 \
  } while (false)
