#pragma once
// HDF5 time-series files (docs/formats.md):
//   /time                      float64[n], attribute unit = "s"
//   /channels/<name>           float64[n], attributes unit, description (name is the dotted
//                              signal name, e.g. "test.sensor.ram_position")
//   root attributes            format = "emaphm-timeseries", format_version = 1, and one
//                              string attribute per metadata entry (seed, version, parameters...)
// Channel order is kept in the root attribute "channel_order" (newline separated).
// Files are written with fixed creation properties (no timestamps) so that the same data gives
// the same bytes, and atomically (temporary file + rename).

#include <string>

#include "emaphm/core/time_series.h"

namespace emaphm::io {

/// Writes `ts` to `path` atomically. Throws std::runtime_error on HDF5 failure.
void WriteTimeSeriesHdf5(const std::string& path, const TimeSeries& ts);

/// Reads a file written by WriteTimeSeriesHdf5 (or any file with that layout). Throws
/// InputError naming the file and dataset on missing datasets, length mismatch or a
/// non-increasing time vector.
[[nodiscard]] TimeSeries ReadTimeSeriesHdf5(const std::string& path);

/// True if the file starts with the HDF5 signature.
[[nodiscard]] bool IsHdf5File(const std::string& path);

}  // namespace emaphm::io
