#pragma once
// Incremental time-series writers: rows are appended while a simulation produces them, so a run
// of any length needs memory for one block of rows only. They write exactly the formats of
// WriteTimeSeriesHdf5 and WriteTimeSeriesCsv (docs/formats.md); the whole-series writers are
// built on them, so both paths give the same bytes for the same data.
//
// The file is written under a temporary name beside the target and renamed by Commit(); a
// writer destroyed without Commit() (an exception, a failed run) leaves nothing behind.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/io/csv.h"

namespace emaphm::io {

/// Name, unit and one-line description of a written channel.
struct ChannelSpec {
  std::string name;
  std::string unit;
  std::string description;
};

class TimeSeriesWriter {
 public:
  virtual ~TimeSeriesWriter() = default;
  /// Appends one row: time [s] and one value per channel, in channel order.
  virtual void AppendRow(double time, const double* values) = 0;
  /// Appends `n` rows given column-wise: time[0..n) and columns[c][0..n) per channel.
  virtual void AppendColumns(std::size_t n, const double* time,
                             const std::vector<const double*>& columns) = 0;
  /// Finishes the file (metadata, flush) and renames it onto the target. Throws
  /// std::runtime_error on I/O failure. No call is allowed afterwards.
  virtual void Commit() = 0;
  [[nodiscard]] virtual std::size_t rows() const = 0;
  [[nodiscard]] virtual const std::vector<ChannelSpec>& channels() const = 0;
};

struct WriterOptions {
  /// Rows buffered in memory between writes; the HDF5 chunk length (capped by expected_rows).
  std::size_t block_rows = 4096;
  /// Number of rows the caller expects (0 = unknown). Only sizes chunks; more or fewer rows are
  /// fine.
  std::size_t expected_rows = 0;
  /// CSV only: delimiter and significant digits (CsvWriteOptions::channels is ignored: the
  /// writer's channels are the ones given).
  CsvWriteOptions csv;
};

/// HDF5 writer (layout of WriteTimeSeriesHdf5; datasets chunked and extendible).
[[nodiscard]] std::unique_ptr<TimeSeriesWriter> OpenHdf5Writer(
    const std::string& path, std::vector<ChannelSpec> channels,
    std::map<std::string, std::string> metadata, const WriterOptions& options = {});

/// CSV writer (the format of WriteTimeSeriesCsv).
[[nodiscard]] std::unique_ptr<TimeSeriesWriter> OpenCsvWriter(
    const std::string& path, std::vector<ChannelSpec> channels,
    const std::map<std::string, std::string>& metadata, const WriterOptions& options = {});

}  // namespace emaphm::io
