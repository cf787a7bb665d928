#include "emaphm/io/csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/core/units.h"
#include "emaphm/io/time_series_writer.h"

namespace emaphm::io {

namespace {

struct Field {
  std::string text;
  int column;  // 1-based
};

// Splits one logical record starting at `pos`; advances pos past the line end. Handles quoted
// fields (which may contain delimiters, doubled quotes and newlines).
std::vector<Field> SplitRecord(std::string_view text, std::size_t& pos, char delim,
                               const std::string& file, int& line) {
  std::vector<Field> fields;
  std::string cur;
  int col = 1;
  int field_col = 1;
  bool in_quotes = false;
  bool was_quoted = false;
  const int start_line = line;
  while (pos < text.size()) {
    const char c = text[pos];
    if (in_quotes) {
      if (c == '"') {
        if (pos + 1 < text.size() && text[pos + 1] == '"') {
          cur.push_back('"');
          pos += 2;
          col += 2;
          continue;
        }
        in_quotes = false;
        ++pos;
        ++col;
        continue;
      }
      if (c == '\n') {
        ++line;
        col = 0;
      }
      cur.push_back(c);
      ++pos;
      ++col;
      continue;
    }
    if (c == '"' && cur.empty() && !was_quoted) {
      in_quotes = true;
      was_quoted = true;
      ++pos;
      ++col;
      continue;
    }
    if (c == delim) {
      fields.push_back({std::move(cur), field_col});
      cur.clear();
      was_quoted = false;
      ++pos;
      ++col;
      field_col = col;
      continue;
    }
    if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') {
      ++pos;
      continue;
    }
    if (c == '\n') {
      ++pos;
      fields.push_back({std::move(cur), field_col});
      ++line;
      return fields;
    }
    cur.push_back(c);
    ++pos;
    ++col;
  }
  if (in_quotes) {
    throw InputError(SourceMark{file, start_line, field_col}, "", "unterminated quoted field");
  }
  fields.push_back({std::move(cur), field_col});
  ++line;
  return fields;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool ParseDouble(std::string_view s, double* out) {
  s = Trim(s);
  if (s.empty() || s == "nan" || s == "NaN" || s == "NAN") {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s.front() == '+') s.remove_prefix(1);
  const auto res = std::from_chars(s.data(), s.data() + s.size(), *out);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

}  // namespace

CsvTable CsvTable::ReadFile(const std::string& path, const CsvReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceMark{path, 0, 0}, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path, options);
}

CsvTable CsvTable::Parse(std::string_view text, const std::string& name,
                         const CsvReadOptions& options) {
  CsvTable t;
  t.file_ = name;
  std::size_t pos = 0;
  int line = 1;
  // Leading comments and blank lines.
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::string_view l =
        text.substr(pos, eol == std::string_view::npos ? text.size() - pos : eol - pos);
    const std::string_view tl = Trim(l);
    if (tl.empty() || (options.allow_comments && tl.front() == '#')) {
      if (!tl.empty()) {
        std::string_view c = tl.substr(1);
        if (!c.empty() && c.front() == ' ') c.remove_prefix(1);
        t.comments_.emplace_back(c);
      }
      pos = eol == std::string_view::npos ? text.size() : eol + 1;
      ++line;
      continue;
    }
    break;
  }
  if (pos >= text.size()) throw InputError(SourceMark{name, line, 0}, "", "no header line");
  t.header_line_ = line;
  for (auto& f : SplitRecord(text, pos, options.delimiter, name, line)) {
    t.header_.emplace_back(Trim(f.text));
  }
  for (std::size_t i = 0; i < t.header_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (t.header_[i] == t.header_[j]) {
        throw InputError(SourceMark{name, t.header_line_, 0}, t.header_[i], "duplicate column");
      }
    }
  }
  const std::size_t ncol = t.header_.size();
  while (pos < text.size()) {
    const int row_line = line;
    // Skip blank lines.
    if (text[pos] == '\n' || (text[pos] == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n')) {
      pos = text.find('\n', pos) + 1;
      ++line;
      continue;
    }
    auto fields = SplitRecord(text, pos, options.delimiter, name, line);
    if (fields.size() != ncol) {
      throw InputError(SourceMark{name, row_line, 0}, "",
                       fmt::format("row has {} fields but the header has {}", fields.size(), ncol));
    }
    t.line_.push_back(row_line);
    for (auto& f : fields) {
      t.cells_.push_back(std::move(f.text));
      t.cell_column_.push_back(f.column);
    }
  }
  return t;
}

int CsvTable::ColumnIndex(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(std::string_view name) const {
  const int i = ColumnIndex(name);
  if (i < 0) {
    throw InputError(SourceMark{file_, header_line_, 0}, std::string(name), "missing column");
  }
  return i;
}

std::string_view CsvTable::Cell(std::size_t row, std::size_t col) const {
  return cells_[row * header_.size() + col];
}

int CsvTable::column_of_cell(std::size_t row, std::size_t col) const {
  return cell_column_[row * header_.size() + col];
}

SourceMark CsvTable::MarkOf(std::size_t row, std::size_t col) const {
  return SourceMark{file_, line_[row], column_of_cell(row, col)};
}

double CsvTable::Number(std::size_t row, std::size_t col) const {
  double v = 0;
  if (!ParseDouble(Cell(row, col), &v)) {
    throw InputError(MarkOf(row, col), header_[col],
                     fmt::format("expected a number, got '{}'", Cell(row, col)));
  }
  return v;
}

std::vector<double> CsvTable::NumericColumn(std::size_t col) const {
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = Number(r, col);
  return out;
}

std::vector<double> CsvTable::NumericColumn(std::string_view name) const {
  return NumericColumn(static_cast<std::size_t>(RequireColumn(name)));
}

void SplitNameUnit(std::string_view field, std::string* name, std::string* unit) {
  field = Trim(field);
  const std::size_t open = field.rfind('[');
  if (open != std::string_view::npos && !field.empty() && field.back() == ']') {
    *name = std::string(Trim(field.substr(0, open)));
    *unit = std::string(Trim(field.substr(open + 1, field.size() - open - 2)));
  } else {
    *name = std::string(field);
    unit->clear();
  }
}

namespace {

std::string CsvHeader(const std::vector<ChannelSpec>& channels,
                      const std::map<std::string, std::string>& metadata, char delimiter) {
  std::string out = "# emaphm time series\n";
  for (const auto& [k, v] : metadata) {
    // Keep metadata on one line each: newlines become spaces.
    std::string vv = v;
    for (char& ch : vv) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
    out += fmt::format("# {}: {}\n", k, vv);
  }
  out += "time [s]";
  for (const auto& c : channels) {
    out += delimiter;
    out += fmt::format("{} [{}]", c.name, c.unit);
  }
  out += '\n';
  return out;
}

// std::to_chars: shortest text that round-trips exactly (or fixed significant digits),
// locale-independent, and far faster than printf-style formatting.
class CsvRowFormatter {
 public:
  explicit CsvRowFormatter(const CsvWriteOptions& o)
      : delimiter_(o.delimiter), digits_(o.significant_digits), shortest_(o.significant_digits >= 17) {}
  void Put(std::string* out, double v) const {
    char tmp[64];
    const auto res = shortest_ ? std::to_chars(tmp, tmp + sizeof tmp, v)
                               : std::to_chars(tmp, tmp + sizeof tmp, v,
                                               std::chars_format::general, digits_);
    out->append(tmp, res.ptr);
  }
  char delimiter() const { return delimiter_; }

 private:
  char delimiter_;
  int digits_;
  bool shortest_;
};

class CsvWriter final : public TimeSeriesWriter {
 public:
  CsvWriter(const std::string& path, std::vector<ChannelSpec> channels,
            const std::map<std::string, std::string>& metadata, const WriterOptions& options)
      : out_(path), channels_(std::move(channels)), format_(options.csv) {
    file_ = std::fopen(out_.temp_path().c_str(), "wb");
    if (!file_) throw WriteError();
    block_ = std::max<std::size_t>(1, options.block_rows);
    text_ = CsvHeader(channels_, metadata, format_.delimiter());
    text_.reserve(block_ * (channels_.size() + 1) * 24);
  }
  ~CsvWriter() override {
    if (file_) std::fclose(file_);
  }

  void AppendRow(double time, const double* values) override {
    format_.Put(&text_, time);
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      text_.push_back(format_.delimiter());
      format_.Put(&text_, values[c]);
    }
    text_.push_back('\n');
    ++rows_;
    if (++pending_ >= block_) Flush();
  }

  void AppendColumns(std::size_t n, const double* time,
                     const std::vector<const double*>& columns) override {
    EMAPHM_CHECK(columns.size() == channels_.size(), "AppendColumns: wrong number of columns");
    std::vector<double> row(columns.size());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < columns.size(); ++c) row[c] = columns[c][i];
      AppendRow(time[i], row.data());
    }
  }

  void Commit() override {
    Flush();
    const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed) throw WriteError();
    out_.Commit();
  }

  [[nodiscard]] std::size_t rows() const override { return rows_; }
  [[nodiscard]] const std::vector<ChannelSpec>& channels() const override { return channels_; }

 private:
  [[nodiscard]] std::runtime_error WriteError() const {
    return std::runtime_error(
        fmt::format("cannot write '{}': {}", out_.target(), std::strerror(errno)));
  }
  void Flush() {
    if (!text_.empty() && std::fwrite(text_.data(), 1, text_.size(), file_) != text_.size()) {
      throw WriteError();
    }
    text_.clear();
    pending_ = 0;
  }

  AtomicOutputFile out_;
  std::vector<ChannelSpec> channels_;
  CsvRowFormatter format_;
  std::FILE* file_ = nullptr;
  std::size_t block_ = 1;
  std::string text_;
  std::size_t pending_ = 0;
  std::size_t rows_ = 0;
};

std::vector<ChannelSpec> SpecsOf(const std::vector<const Channel*>& chans) {
  std::vector<ChannelSpec> specs;
  for (const Channel* c : chans) specs.push_back({c->name, c->unit, c->description});
  return specs;
}

std::vector<const Channel*> ChannelsToWrite(const TimeSeries& ts, const CsvWriteOptions& options) {
  std::vector<const Channel*> chans;
  if (options.channels.empty()) {
    for (const auto& c : ts.channels()) chans.push_back(&c);
  } else {
    for (const auto& n : options.channels) chans.push_back(&ts.Get(n));
  }
  return chans;
}

}  // namespace

std::unique_ptr<TimeSeriesWriter> OpenCsvWriter(const std::string& path,
                                                std::vector<ChannelSpec> channels,
                                                const std::map<std::string, std::string>& metadata,
                                                const WriterOptions& options) {
  return std::make_unique<CsvWriter>(path, std::move(channels), metadata, options);
}

std::string FormatTimeSeriesCsv(const TimeSeries& ts, const CsvWriteOptions& options) {
  const auto chans = ChannelsToWrite(ts, options);
  std::string out = CsvHeader(SpecsOf(chans), ts.metadata(), options.delimiter);
  const CsvRowFormatter format(options);
  out.reserve(out.size() + ts.size() * (chans.size() + 1) * 12);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    format.Put(&out, ts.time()[i]);
    for (const Channel* c : chans) {
      out.push_back(options.delimiter);
      format.Put(&out, c->values[i]);
    }
    out.push_back('\n');
  }
  return out;
}

void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts,
                        const CsvWriteOptions& options) {
  const auto chans = ChannelsToWrite(ts, options);
  WriterOptions wo;
  wo.csv = options;
  auto writer = OpenCsvWriter(path, SpecsOf(chans), ts.metadata(), wo);
  std::vector<const double*> columns;
  for (const Channel* c : chans) columns.push_back(c->values.data());
  writer->AppendColumns(ts.size(), ts.time().data(), columns);
  writer->Commit();
}

TimeSeries ReadTimeSeriesCsv(const std::string& path) {
  const CsvTable t = CsvTable::ReadFile(path);
  if (t.columns() < 1) throw InputError(SourceMark{path, 1, 1}, "", "no columns");
  TimeSeries ts;
  std::string name, unit;
  SplitNameUnit(t.header()[0], &name, &unit);
  if (name != "time") {
    throw InputError(SourceMark{path, 0, 0}, t.header()[0], "first column must be 'time [s]'");
  }
  ts.time() = t.NumericColumn(std::size_t{0});
  if (!unit.empty() && unit != "s") {
    if (!SameDimension(unit, "s")) {
      throw InputError(SourceMark{path, 0, 0}, "time", fmt::format("time unit '{}' is not a time", unit));
    }
    for (double& v : ts.time()) v = ToSi(v, unit);
  }
  for (std::size_t c = 1; c < t.columns(); ++c) {
    SplitNameUnit(t.header()[c], &name, &unit);
    ts.Add(name, unit, "", t.NumericColumn(c));
  }
  for (const auto& line : t.comments()) {
    const std::size_t colon = line.find(": ");
    if (colon != std::string::npos) ts.metadata()[line.substr(0, colon)] = line.substr(colon + 2);
  }
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (!(ts.time()[i] > ts.time()[i - 1])) {
      throw InputError(SourceMark{path, t.line_of_row(i), 1}, "time",
                       "time is not strictly increasing");
    }
  }
  return ts;
}

}  // namespace emaphm::io
