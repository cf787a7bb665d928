#pragma once
// CSV reading and writing.
//
// CsvTable reads RFC 4180 CSV (comma separated, optional double quotes, '#' comment lines
// before the header) and keeps every cell as text with its file line, so a bad value is
// reported as "file:line:column: 'column_name': expected a number, got 'x'".
//
// The time-series CSV format written by WriteTimeSeriesCsv (docs/formats.md):
//   # emaphm time series
//   # <metadata key>: <value>          (one comment line per metadata entry)
//   time [s],test.sensor.ram_position [m],...
//   0,0.0123,...
// Numbers are written in the shortest form that round-trips exactly (std::to_chars).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/time_series.h"

namespace emaphm::io {

struct CsvReadOptions {
  char delimiter = ',';
  bool allow_comments = true;  ///< skip lines starting with '#' before the header
};

class CsvTable {
 public:
  /// Reads a whole file. Throws InputError naming file:line:column for unterminated quotes,
  /// rows with the wrong number of fields, an empty file or a missing header.
  static CsvTable ReadFile(const std::string& path, const CsvReadOptions& options = {});
  /// Parses CSV text; `name` is used as the file name in messages.
  static CsvTable Parse(std::string_view text, const std::string& name,
                        const CsvReadOptions& options = {});

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }
  /// Comment lines before the header, without the leading '#' and one space.
  [[nodiscard]] const std::vector<std::string>& comments() const { return comments_; }
  [[nodiscard]] std::size_t rows() const { return line_.size(); }
  [[nodiscard]] std::size_t columns() const { return header_.size(); }

  /// Column index or -1.
  [[nodiscard]] int ColumnIndex(std::string_view name) const;
  /// Column index; throws InputError "missing column 'x'" naming the header line.
  [[nodiscard]] int RequireColumn(std::string_view name) const;

  [[nodiscard]] std::string_view Cell(std::size_t row, std::size_t col) const;
  /// Cell as a finite or NaN double (empty cell, "nan", "NaN" give NaN). Throws InputError at
  /// file:line:column for anything that is not a number.
  [[nodiscard]] double Number(std::size_t row, std::size_t col) const;
  [[nodiscard]] std::vector<double> NumericColumn(std::size_t col) const;
  [[nodiscard]] std::vector<double> NumericColumn(std::string_view name) const;
  /// 1-based line in the file of data row `row`; 1-based column of field `col` in that line.
  [[nodiscard]] int line_of_row(std::size_t row) const { return line_[row]; }
  [[nodiscard]] int column_of_cell(std::size_t row, std::size_t col) const;
  /// Mark of a cell (for messages).
  [[nodiscard]] SourceMark MarkOf(std::size_t row, std::size_t col) const;

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::vector<std::string> comments_;
  int header_line_ = 0;
  std::vector<std::string> cells_;        // row-major, rows() * columns()
  std::vector<int> cell_column_;          // 1-based text column of each cell
  std::vector<int> line_;                 // file line of each row
};

struct CsvWriteOptions {
  char delimiter = ',';
  /// Names of the channels to write (empty = all), in this order.
  std::vector<std::string> channels;
  int significant_digits = 17;  ///< 17 = shortest exact round trip; fewer = rounded
};

/// Splits a header field "name [unit]" into name and unit ("" if no brackets).
void SplitNameUnit(std::string_view field, std::string* name, std::string* unit);

/// Serialises a time series in the format above.
[[nodiscard]] std::string FormatTimeSeriesCsv(const TimeSeries& ts,
                                              const CsvWriteOptions& options = {});
/// Writes a time series atomically (temporary file + rename).
void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts,
                        const CsvWriteOptions& options = {});
/// Reads a CSV whose header fields are "name [unit]"; the first column must be time. Units
/// stay as written (use a ChannelMap to convert foreign files to SI).
[[nodiscard]] TimeSeries ReadTimeSeriesCsv(const std::string& path);

}  // namespace emaphm::io
