#include "emaphm/core/time_series.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm {

Channel& TimeSeries::Add(std::string name, std::string unit, std::string description,
                         std::vector<double> values) {
  EMAPHM_CHECK(Find(name) == nullptr, "duplicate channel " + name);
  channels_.push_back(Channel{std::move(name), std::move(unit), std::move(description),
                              std::move(values)});
  return channels_.back();
}

const Channel* TimeSeries::Find(std::string_view name) const {
  for (const auto& c : channels_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Channel* TimeSeries::Find(std::string_view name) {
  for (auto& c : channels_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

const Channel& TimeSeries::Get(std::string_view name) const {
  const Channel* c = Find(name);
  if (c == nullptr) throw InputError(fmt::format("missing channel '{}'", name));
  return *c;
}

std::string TimeSeries::Validate() const {
  std::set<std::string> names;
  for (const auto& c : channels_) {
    if (!names.insert(c.name).second) return fmt::format("duplicate channel '{}'", c.name);
    if (c.values.size() != time_.size()) {
      return fmt::format("channel '{}' has {} samples but time has {}", c.name, c.values.size(),
                         time_.size());
    }
  }
  for (std::size_t i = 0; i < time_.size(); ++i) {
    if (!std::isfinite(time_[i])) return fmt::format("time is not finite at sample {}", i);
    if (i > 0 && !(time_[i] > time_[i - 1])) {
      return fmt::format("time is not strictly increasing at sample {} (t = {} after {})", i,
                         time_[i], time_[i - 1]);
    }
  }
  return {};
}

void TimeSeries::Reserve(std::size_t n) {
  time_.reserve(n);
  for (auto& c : channels_) c.values.reserve(n);
}

}  // namespace emaphm
