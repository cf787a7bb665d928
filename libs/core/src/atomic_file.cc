#include "emaphm/core/atomic_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace emaphm {

namespace {

// Registry of live temporary paths read by the signal handler: fixed storage, lock-free atomic
// states (kFree -> kFilling -> kLive -> kFree), no allocation.
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kMaxPath];
};
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

int Register(const std::string& path) {
  if (path.size() + 1 > kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].state.store(kLive, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void Unregister(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kFree, std::memory_order_release);
}

extern "C" void CleanupAndReraise(int sig) {
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) == kLive) ::unlink(s.path);
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

}  // namespace

void InstallTemporaryFileCleanup() {
  struct sigaction sa {};
  sa.sa_handler = CleanupAndReraise;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // keep "ignored" (e.g. nohup, background jobs)
    ::sigaction(sig, &sa, nullptr);
  }
}

AtomicOutputFile::AtomicOutputFile(std::string target) : target_(std::move(target)) {
  namespace fs = std::filesystem;
  const fs::path p(target_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  temp_ = (dir / fmt::format(".{}.tmp{}", p.filename().string(), ::getpid())).string();
  slot_ = Register(temp_);
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    Unregister(slot_);
    std::error_code ec;
    const bool is_dir = fs::is_directory(target_, ec);
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", target_, is_dir ? "it is a directory" : why));
  }
  ::close(fd);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) std::remove(temp_.c_str());
  Unregister(slot_);
}

void AtomicOutputFile::Commit() {
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    throw std::runtime_error(fmt::format("cannot write '{}': {}", target_, why));
  }
  committed_ = true;
  Unregister(slot_);
  slot_ = -1;
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicOutputFile out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary | std::ios::trunc);
    if (!f) {
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
    }
    f.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    f.flush();
    if (!f) {
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
    }
  }
  out.Commit();
}

}  // namespace emaphm
