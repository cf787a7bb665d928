#pragma once
// Named, unit-carrying time series: the common currency between the simulator, recorded
// test-stand data, diagnosis and the writers. Channel names are signal identities
// ("test.sensor.ram_position"); units live beside them, never inside the name.

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace emaphm {

struct Channel {
  std::string name;         ///< dotted signal name
  std::string unit;         ///< SI unit string ("m", "A", "K", "N", "1" for dimensionless)
  std::string description;  ///< one line for file metadata
  std::vector<double> values;
};

/// Uniform- or non-uniformly sampled multichannel series. Every channel has time().size()
/// samples (checked by Validate()).
class TimeSeries {
 public:
  TimeSeries() = default;

  [[nodiscard]] std::vector<double>& time() { return time_; }
  [[nodiscard]] const std::vector<double>& time() const { return time_; }
  [[nodiscard]] std::size_t size() const { return time_.size(); }
  [[nodiscard]] std::size_t channel_count() const { return channels_.size(); }

  /// Adds a channel and returns it (the reference is invalidated by the next Add). Aborts if
  /// the name already exists.
  Channel& Add(std::string name, std::string unit, std::string description = {},
               std::vector<double> values = {});
  [[nodiscard]] const Channel* Find(std::string_view name) const;
  [[nodiscard]] Channel* Find(std::string_view name);
  /// Channel by name; throws InputError("missing channel 'x'") when absent.
  [[nodiscard]] const Channel& Get(std::string_view name) const;

  [[nodiscard]] const std::vector<Channel>& channels() const { return channels_; }
  [[nodiscard]] std::vector<Channel>& channels() { return channels_; }

  /// Free-form metadata written beside the data (seed, version, resolved parameters as JSON...).
  [[nodiscard]] std::map<std::string, std::string>& metadata() { return metadata_; }
  [[nodiscard]] const std::map<std::string, std::string>& metadata() const { return metadata_; }

  /// Empty string if consistent, otherwise a description of the first problem
  /// (length mismatch, non-monotonic time, duplicate name).
  [[nodiscard]] std::string Validate() const;

  /// Reserves capacity in time and every channel.
  void Reserve(std::size_t n);

 private:
  std::vector<double> time_;
  std::vector<Channel> channels_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace emaphm
