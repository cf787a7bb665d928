#pragma once
// What kind of file a path names, from the file system, its signature and its extension, so a
// reader given the wrong kind (a directory, an HDF5 file where YAML is expected, a YAML file
// where data are expected) can say what it got and what it expected instead of failing in its
// own parser.

#include <string>

#include "emaphm/core/enum_names.h"

namespace emaphm {

enum class FileKind { kMissing, kDirectory, kHdf5, kYaml, kJson, kCsv, kHtml, kOther };
constexpr auto EnumNames(FileKind) {
  return std::array{
      EnumEntry{FileKind::kMissing, "missing"}, EnumEntry{FileKind::kDirectory, "directory"},
      EnumEntry{FileKind::kHdf5, "HDF5"},       EnumEntry{FileKind::kYaml, "YAML"},
      EnumEntry{FileKind::kJson, "JSON"},       EnumEntry{FileKind::kCsv, "CSV"},
      EnumEntry{FileKind::kHtml, "HTML"},       EnumEntry{FileKind::kOther, "other"}};
}

/// kMissing if nothing exists at `path`, kDirectory for a directory, kHdf5 if the file starts
/// with the HDF5 signature (at byte 0, 512, 1024 or 2048), otherwise from the extension
/// (.yaml/.yml, .json, .csv/.tsv/.txt, .html/.htm; case-insensitive), else kOther.
[[nodiscard]] FileKind DetectFileKind(const std::string& path);

/// "a directory", "an HDF5 file", "a YAML file", ... for messages.
[[nodiscard]] std::string DescribeFileKind(FileKind kind);

}  // namespace emaphm
