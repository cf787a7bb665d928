#pragma once
// Field readers shared by the design model's YAML loaders (model_yaml.cc, model_settings.cc):
// id references with their positions, and range-checked numbers.
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/yaml.h"
#include "emaphm/design/model.h"

namespace emaphm::design::detail {

using yaml::Node;

inline Ref ReadRef(const Node& n) { return Ref{n.As<std::string>(), n.mark(), n.path()}; }

inline std::optional<Ref> OptionalRef(const Node& map, std::string_view key) {
  auto c = map.Optional(key);
  if (!c || c->IsNull()) return std::nullopt;
  return ReadRef(*c);
}

/// A list of ids; a single scalar is accepted as a one-element list.
inline std::vector<Ref> RefList(const Node& map, std::string_view key) {
  std::vector<Ref> out;
  auto c = map.Optional(key);
  if (!c || c->IsNull()) return out;
  if (c->IsScalar()) {
    out.push_back(ReadRef(*c));
    return out;
  }
  for (const Node& item : c->Items()) out.push_back(ReadRef(item));
  return out;
}

inline double NonNegative(const Node& map, std::string_view key, double def) {
  auto c = map.Optional(key);
  if (!c) return def;
  const double v = c->As<double>();
  if (!(v >= 0) || !std::isfinite(v)) throw c->Error(fmt::format("must be >= 0, got {}", v));
  return v;
}

inline double Probability(const Node& map, std::string_view key, double def, bool allow_zero) {
  auto c = map.Optional(key);
  if (!c) return def;
  const double v = c->As<double>();
  if (!(v <= 1.0) || !(allow_zero ? v >= 0.0 : v > 0.0)) {
    throw c->Error(
        fmt::format("must be a probability in {}0, 1], got {}", allow_zero ? "[" : "(", v));
  }
  return v;
}

inline std::string Id(const Node& map) {
  const Node c = map.Child("id");
  std::string id = c.As<std::string>();
  if (id.empty()) throw c.Error("id must not be empty");
  for (char ch : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' ||
                    ch == '-' || ch == '/';
    if (!ok) throw c.Error(fmt::format("id '{}' may contain only letters, digits and _ . - /", id));
  }
  return id;
}

/// Reads the `analysis:` settings of the root model file (model_settings.cc).
void ParseSettings(const Node& n, ModelSettings* s);

}  // namespace emaphm::design::detail
