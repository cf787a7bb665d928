#include "emaphm/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace emaphm {

AtomicOutputFile::AtomicOutputFile(std::string target) : target_(std::move(target)) {
  namespace fs = std::filesystem;
  const fs::path p(target_);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  temp_ = (dir / fmt::format(".{}.tmp{}", p.filename().string(), ::getpid())).string();
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicOutputFile::Commit() {
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_.c_str());
    throw std::runtime_error(fmt::format("cannot write '{}': {}", target_, why));
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicOutputFile out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(fmt::format("cannot create '{}'", out.temp_path()));
    f.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    f.flush();
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", out.temp_path()));
  }
  out.Commit();
}

}  // namespace emaphm
