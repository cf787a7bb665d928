#pragma once
// Channel maps: how the columns of a recorded file become the project's named channels in SI
// units. This is the general entry path for test-stand or aircraft data (docs/formats.md).
//
// YAML form (a map, usually under a `channel_map:` key of a config file):
//   time: {column: t, unit: ms}                   # default {column: time, unit: s}
//   channels:
//     test.sensor.ram_position: {column: pos_mm, unit: mm}
//     cmd.position:             {column: set_point, unit: mm}
//     test.sensor.ram_position_error:              # linear combination of columns
//       combine: {set_point: 1.0, position_error: -1.0}
//       unit: mm
//     bed.sensor.load_cell: {column: load, unit: kgf, gain: -1.0, offset: 0.0, optional: true}
// Every value is converted with  si = ToSi(gain * sum_k(c_k * column_k) + offset, unit).
// For an HDF5 or emaphm CSV input the `column` is the source channel name; if `unit` is
// omitted the source channel's own unit is used.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/time_series.h"
#include "emaphm/core/yaml.h"
#include "emaphm/io/csv.h"

namespace emaphm::io {

struct ChannelSource {
  std::string column;
  double coefficient = 1.0;
};

struct ChannelMapping {
  std::string channel;                 ///< project channel name
  std::vector<ChannelSource> sources;  ///< one entry for `column:`, several for `combine:`
  std::string unit;                    ///< unit of the file values ("" = source's own unit)
  double gain = 1.0;
  double offset = 0.0;                 ///< in `unit`, added after gain
  bool optional = false;               ///< absent columns are skipped instead of an error
  SourceMark mark;                     ///< where the mapping was declared
};

struct ChannelMap {
  std::string time_column = "time";
  std::string time_unit = "s";
  SourceMark mark;
  std::vector<ChannelMapping> channels;

  /// Parses the YAML form above; unknown keys, unknown units and duplicates are InputErrors.
  static ChannelMap FromYaml(const yaml::Node& node);
  [[nodiscard]] const ChannelMapping* Find(std::string_view channel) const;
};

/// What to do with NaN (empty) samples after mapping.
enum class NanPolicy { kError, kKeep };

struct ApplyOptions {
  bool require_monotonic_time = true;  ///< error naming the row if time does not increase
  NanPolicy nan_policy = NanPolicy::kError;
};

/// Maps a raw CSV table. Errors name the file, line and column (or the mapping's YAML mark for a
/// missing column).
[[nodiscard]] TimeSeries ApplyChannelMap(const ChannelMap& map, const CsvTable& table,
                                         const ApplyOptions& options = {});
/// Maps a time series read from HDF5 / emaphm CSV (`file` names it in messages).
[[nodiscard]] TimeSeries ApplyChannelMap(const ChannelMap& map, const TimeSeries& source,
                                         const std::string& file,
                                         const ApplyOptions& options = {});

/// Loads an HDF5 or CSV time series (detected by content). With a map, the map is applied;
/// without, an emaphm-format file is read as is. NaN samples are an error unless the options
/// say otherwise.
[[nodiscard]] TimeSeries LoadTimeSeries(const std::string& path, const ChannelMap* map = nullptr,
                                        const ApplyOptions& options = {});

/// Throws InputError naming `file` and the channel if `ts` lacks `name` or its unit has a
/// different dimension from `si_unit`. Converts the channel to SI in place if needed.
void RequireChannel(TimeSeries& ts, std::string_view name, std::string_view si_unit,
                    const std::string& file);

}  // namespace emaphm::io
