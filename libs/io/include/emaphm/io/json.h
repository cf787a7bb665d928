#pragma once
// JSON output helpers. Results are nlohmann::json objects (keys sorted, so output is
// deterministic); numbers are printed in shortest round-trip form.

#include <string>

#include <nlohmann/json.hpp>

namespace emaphm::io {

/// Pretty-printed JSON text with a trailing newline.
[[nodiscard]] std::string FormatJson(const nlohmann::json& j, int indent = 2);
/// Writes FormatJson(j) to `path` atomically ("-" writes to stdout).
void WriteJsonAtomically(const std::string& path, const nlohmann::json& j, int indent = 2);
/// Reads a JSON file; throws InputError with line and column on a syntax error.
[[nodiscard]] nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace emaphm::io
