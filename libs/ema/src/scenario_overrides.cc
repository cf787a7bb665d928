#include "emaphm/ema/scenario_overrides.h"

#include <fmt/format.h>

#include <set>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"
#include "emaphm/ema/parameters.h"

namespace emaphm::ema {

namespace {

std::string KeyOf(const std::string& set) { return set.substr(0, set.find('=')); }

// "faults[0].value" -> "faults.0.value" (the error's key path in the --set spelling).
std::string DottedPath(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '[') {
      out += '.';
    } else if (c != ']') {
      out += c;
    }
  }
  return out;
}

}  // namespace

void CheckSetArguments(const std::vector<std::string>& sets) {
  const auto& table = BedParameterTable();
  std::set<std::string> prefixes;  // first parts of parameter names: test, load, bed, ...
  for (const auto& name : table.Names()) prefixes.insert(name.substr(0, name.find('.')));
  for (const std::string& set : sets) {
    const auto eq = set.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(fmt::format("--set {}: expected key=value (e.g. --set duration=30)", set));
    }
    std::string key = set.substr(0, eq);
    if (key.rfind("parameters.", 0) == 0)
      key = key.substr(11);
    else if (!prefixes.count(key.substr(0, key.find('.'))))
      continue;  // a scenario key path
    if (table.Find(key) >= 0) continue;
    const std::string near = yaml::ClosestMatch(key, table.Names());
    throw InputError(fmt::format(
        "--set {}: unknown parameter '{}'{} (list them with 'emaphm targets')", set, key,
        near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near)));
  }
}

void AttributeSetErrors(const std::vector<std::string>& sets, const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& e) {
    const SourceMark& m = e.mark();
    const bool edited_node = m.line == 0 || (m.line == 1 && m.column == 1);
    if (!edited_node || e.key().empty()) throw;
    const std::string err_key = DottedPath(e.key());
    for (auto it = sets.rbegin(); it != sets.rend(); ++it) {  // the last --set of a key wins
      const std::string key = KeyOf(*it);
      const bool same =
          err_key == key || err_key == "parameters." + key || key.rfind(err_key + ".", 0) == 0;
      if (same) throw InputError(fmt::format("--set {}: '{}': {}", *it, e.key(), e.detail()));
    }
    throw;
  }
}

}  // namespace emaphm::ema
