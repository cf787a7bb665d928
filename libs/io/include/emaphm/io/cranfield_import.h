#pragma once
// Importer for recorded rig cycles in the layout of the Cranfield linear-actuator fault data set
// (../shared/data/cranfield-linear-actuator/README.md): one CSV per health condition, named
// after it ("normal.csv", "lackLubrication1.csv", "spalling6.csv", ...), rows grouped into
// cycles by the `group` column, with `run` (test repetition) and `fault_type` (stage) columns.
//
// The physical columns become project channels through a ChannelMap (channel_map.h); the
// bundled map (examples/validation/cranfield_channels.yaml) gives
//   cmd.position [m], test.sensor.ram_position [m] (= set_point - position_error),
//   test.control.position_error [m], test.sensor.bus_current [A], cmd.load [N].
// Each cycle is returned as a TimeSeries (time restarting at the cycle start) with metadata
//   source (file path), first_line (file line of its first row), condition (file stem),
//   run, cycle (group id), fault_stage.

#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/io/channel_map.h"

namespace emaphm::io {

/// YAML text of the bundled channel map (a map with a `channel_map:` key).
[[nodiscard]] std::string_view CranfieldChannelMapYaml();
/// The bundled channel map, parsed.
[[nodiscard]] ChannelMap CranfieldChannelMap();

struct RecordedCyclesFile {
  std::string path;
  std::string condition;           ///< file stem
  std::vector<TimeSeries> cycles;  ///< in file order
};

/// Reads one file. `map` = nullptr uses the bundled map. Throws InputError naming file, line and
/// column for a malformed row or number, a missing column, NaN samples, a cycle whose run, load
/// or fault_type changes within it, a group id that reappears after other groups, or a cycle
/// whose time does not increase.
[[nodiscard]] RecordedCyclesFile ReadCranfieldFile(const std::string& path,
                                                   const ChannelMap* map = nullptr);

/// The *.csv files of a directory, sorted by name. Throws InputError if the directory does not
/// exist or holds none.
[[nodiscard]] std::vector<std::string> ListCranfieldFiles(const std::string& directory);

}  // namespace emaphm::io
