#include "emaphm/core/file_kind.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace emaphm {

namespace {

bool HasHdf5Signature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::streamoff at : {0, 512, 1024, 2048}) {
    char sig[8] = {};
    in.clear();
    in.seekg(at);
    in.read(sig, 8);
    if (in.gcount() != 8) return false;
    if (std::memcmp(sig, kSignature, 8) == 0) return true;
  }
  return false;
}

}  // namespace

FileKind DetectFileKind(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return FileKind::kMissing;
  if (fs::is_directory(st)) return FileKind::kDirectory;
  if (HasHdf5Signature(path)) return FileKind::kHdf5;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return FileKind::kYaml;
  if (ext == ".json") return FileKind::kJson;
  if (ext == ".csv" || ext == ".tsv" || ext == ".txt") return FileKind::kCsv;
  if (ext == ".html" || ext == ".htm") return FileKind::kHtml;
  return FileKind::kOther;
}

std::string DescribeFileKind(FileKind kind) {
  switch (kind) {
    case FileKind::kMissing:
      return "missing";
    case FileKind::kDirectory:
      return "a directory";
    case FileKind::kHdf5:
      return "an HDF5 file";
    case FileKind::kOther:
      return "a file of unknown kind";
    default:
      return fmt::format("a {} file", EnumName(kind));
  }
}

}  // namespace emaphm
