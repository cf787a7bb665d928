#pragma once
// Output files appear whole or not at all: data is written to a temporary file beside the
// target and renamed over it on success, so a failed run never leaves a partial file.

#include <string>

namespace emaphm {

/// Writes `contents` to `path` atomically. Throws std::runtime_error on I/O failure.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// A temporary path beside `target`; Commit() renames it onto the target. If Commit() was not
/// called, the destructor removes the temporary file; so does SIGINT or SIGTERM once
/// InstallTemporaryFileCleanup() has run. The constructor creates the (empty) temporary file, so
/// an unwritable target fails at once with "cannot write '<target>': <OS reason>"
/// (std::runtime_error).
/// Installs SIGINT and SIGTERM handlers that unlink every live temporary file of an
/// AtomicOutputFile, then re-raise the signal with its default action (the process still ends
/// as interrupted). Async-signal-safe: the handler reads a fixed registry of at most 64 paths.
void InstallTemporaryFileCleanup();

class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string target);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// Where the writer should write.
  [[nodiscard]] const std::string& temp_path() const { return temp_; }
  [[nodiscard]] const std::string& target() const { return target_; }
  /// Renames the temporary file onto the target. Throws std::runtime_error on failure.
  void Commit();

 private:
  std::string target_;
  std::string temp_;
  int slot_ = -1;  // index in the signal-cleanup registry, -1 if not registered
  bool committed_ = false;
};

}  // namespace emaphm
