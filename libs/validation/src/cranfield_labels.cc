#include "emaphm/validation/cranfield_labels.h"

#include <algorithm>
#include <cctype>
#include <utility>

namespace emaphm::validation {
namespace {

// The data set's label prefix of each fault type.
constexpr std::array<std::pair<const char*, RigFault>, kRigFaultClasses> kPrefixes = {{
    {"lackLubrication", RigFault::kLubrication},
    {"backlash", RigFault::kBacklash},
    {"spalling", RigFault::kSpalling},
}};

}  // namespace

bool ParseRigCondition(const std::string& label, RigFault* fault, int* stage) {
  if (label == "normal") {
    *fault = RigFault::kNone;
    *stage = 0;
    return true;
  }
  for (const auto& [prefix, f] : kPrefixes) {
    const std::string p(prefix);
    if (label.size() > p.size() && label.compare(0, p.size(), p) == 0) {
      const std::string digits = label.substr(p.size());
      if (digits.size() > 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return false;
      *fault = f;
      *stage = std::stoi(digits);
      return *stage >= 1;
    }
  }
  return false;
}

bool RigConditionLess(const std::string& a, const std::string& b) {
  RigFault fa{}, fb{};
  int sa = 0, sb = 0;
  const bool pa = ParseRigCondition(a, &fa, &sa), pb = ParseRigCondition(b, &fb, &sb);
  if (pa && pb && (fa != fb || sa != sb)) return std::pair(int(fa), sa) < std::pair(int(fb), sb);
  return a < b;
}

std::string RigConditionChoices() {
  std::string out = "normal";
  for (std::size_t i = 0; i < kPrefixes.size(); ++i) {
    out += i + 1 == kPrefixes.size() ? " or " : ", ";
    out += std::string(kPrefixes[i].first) + "<N>";
  }
  return out;
}

}  // namespace emaphm::validation
