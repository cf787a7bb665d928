#include "emaphm/io/channel_map.h"

#include <fmt/format.h>

#include <cmath>

#include "emaphm/core/file_kind.h"
#include "emaphm/core/units.h"
#include "emaphm/io/hdf5.h"

namespace emaphm::io {

namespace {

void CheckUnit(const yaml::Node& node, const std::string& unit) {
  if (!unit.empty() && !LookupUnit(unit)) throw node.Error(fmt::format("unknown unit '{}'", unit));
}

ChannelMapping ParseMapping(const std::string& name, const yaml::Node& n) {
  n.CheckKeys({"column", "combine", "unit", "gain", "offset", "optional"});
  ChannelMapping m;
  m.channel = name;
  m.mark = n.mark();
  const bool has_col = n.Has("column");
  const bool has_comb = n.Has("combine");
  if (has_col == has_comb) throw n.Error("give exactly one of 'column' or 'combine'");
  if (has_col) {
    m.sources.push_back({n.Require<std::string>("column"), 1.0});
  } else {
    for (const auto& [col, coef] : n.Child("combine").Entries()) {
      m.sources.push_back({col, coef.As<double>()});
    }
    if (m.sources.empty()) throw n.Child("combine").Error("needs at least one column");
  }
  if (auto u = n.Optional("unit")) {
    m.unit = u->As<std::string>();
    CheckUnit(*u, m.unit);
  }
  m.gain = n.Get<double>("gain", 1.0);
  m.offset = n.Get<double>("offset", 0.0);
  m.optional = n.Get<bool>("optional", false);
  return m;
}

void ConvertToSi(Channel& c, const std::string& unit) {
  const auto info = LookupUnit(unit);
  if (!info) return;
  for (double& v : c.values) v = info->scale * v + info->offset;
  c.unit = info->si_unit;
}

void CheckTimeAndNan(const TimeSeries& ts, const std::string& file, const ApplyOptions& options,
                     const CsvTable* table) {
  auto mark_of_row = [&](std::size_t row) {
    return table != nullptr ? SourceMark{file, table->line_of_row(row), 0} : SourceMark{file, 0, 0};
  };
  auto row_text = [&](std::size_t row) {
    return table != nullptr ? std::string() : fmt::format(" at sample {}", row);
  };
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (!std::isfinite(ts.time()[i])) {
      throw InputError(mark_of_row(i), "time", "time is missing or not finite" + row_text(i));
    }
    if (options.require_monotonic_time && i > 0 && !(ts.time()[i] > ts.time()[i - 1])) {
      throw InputError(mark_of_row(i), "time",
                       fmt::format("time is not strictly increasing ({} after {}){}", ts.time()[i],
                                   ts.time()[i - 1], row_text(i)));
    }
  }
  if (options.nan_policy == NanPolicy::kKeep) return;
  for (const auto& c : ts.channels()) {
    for (std::size_t i = 0; i < c.values.size(); ++i) {
      if (std::isnan(c.values[i])) {
        throw InputError(mark_of_row(i), c.name, "NaN or empty sample" + row_text(i));
      }
    }
  }
}

}  // namespace

ChannelMap ChannelMap::FromYaml(const yaml::Node& node) {
  node.CheckKeys({"time", "channels"});
  ChannelMap map;
  map.mark = node.mark();
  if (auto t = node.Optional("time")) {
    t->CheckKeys({"column", "unit"});
    map.time_column = t->Get<std::string>("column", "time");
    map.time_unit = t->Get<std::string>("unit", "s");
    if (!SameDimension(map.time_unit, "s")) {
      throw t->Error(fmt::format("time unit '{}' is not a unit of time", map.time_unit));
    }
  }
  for (const auto& [name, n] : node.Child("channels").Entries()) {
    if (map.Find(name) != nullptr) throw n.Error("channel mapped twice");
    map.channels.push_back(ParseMapping(name, n));
  }
  return map;
}

const ChannelMapping* ChannelMap::Find(std::string_view channel) const {
  for (const auto& m : channels) {
    if (m.channel == channel) return &m;
  }
  return nullptr;
}

TimeSeries ApplyChannelMap(const ChannelMap& map, const CsvTable& table,
                           const ApplyOptions& options) {
  TimeSeries ts;
  const int tcol = table.ColumnIndex(map.time_column);
  if (tcol < 0) {
    throw InputError(SourceMark{table.file(), 1, 0}, map.time_column,
                     "missing time column (declared at " + map.mark.ToString() + ")");
  }
  ts.time() = table.NumericColumn(static_cast<std::size_t>(tcol));
  for (double& v : ts.time()) v = ToSi(v, map.time_unit);
  for (const auto& m : map.channels) {
    std::vector<int> cols;
    bool missing = false;
    for (const auto& s : m.sources) {
      const int c = table.ColumnIndex(s.column);
      if (c < 0) {
        if (!m.optional) {
          throw InputError(SourceMark{table.file(), 1, 0}, s.column,
                           fmt::format("missing column for channel '{}' (mapped at {})", m.channel,
                                       m.mark.ToString()));
        }
        missing = true;
      }
      cols.push_back(c);
    }
    if (missing) continue;
    std::vector<double> values(table.rows(), 0.0);
    for (std::size_t k = 0; k < cols.size(); ++k) {
      for (std::size_t r = 0; r < table.rows(); ++r) {
        values[r] += m.sources[k].coefficient * table.Number(r, static_cast<std::size_t>(cols[k]));
      }
    }
    for (double& v : values) v = m.gain * v + m.offset;
    Channel& ch = ts.Add(m.channel, m.unit.empty() ? "1" : m.unit, "", std::move(values));
    ConvertToSi(ch, ch.unit);
  }
  CheckTimeAndNan(ts, table.file(), options, &table);
  return ts;
}

TimeSeries ApplyChannelMap(const ChannelMap& map, const TimeSeries& source,
                           const std::string& file, const ApplyOptions& options) {
  TimeSeries ts;
  ts.metadata() = source.metadata();
  if (map.time_column == "time") {
    ts.time() = source.time();
  } else {
    ts.time() = source.Get(map.time_column).values;
    for (double& v : ts.time()) v = ToSi(v, map.time_unit);
  }
  for (const auto& m : map.channels) {
    std::vector<double> values(source.size(), 0.0);
    std::string unit = m.unit;
    bool missing = false;
    for (const auto& s : m.sources) {
      const Channel* c = source.Find(s.column);
      if (c == nullptr) {
        if (!m.optional) {
          throw InputError(SourceMark{file, 0, 0}, s.column,
                           fmt::format("missing channel for '{}' (mapped at {})", m.channel,
                                       m.mark.ToString()));
        }
        missing = true;
        break;
      }
      if (unit.empty()) unit = c->unit;
      if (m.unit.empty() && !c->unit.empty() && !SameDimension(c->unit, unit)) {
        throw InputError(SourceMark{file, 0, 0}, s.column,
                         fmt::format("unit '{}' does not match '{}'", c->unit, unit));
      }
      for (std::size_t i = 0; i < values.size(); ++i) values[i] += s.coefficient * c->values[i];
    }
    if (missing) continue;
    for (double& v : values) v = m.gain * v + m.offset;
    Channel& ch = ts.Add(m.channel, unit.empty() ? "1" : unit, "", std::move(values));
    ConvertToSi(ch, ch.unit);
  }
  CheckTimeAndNan(ts, file, options, nullptr);
  return ts;
}

TimeSeries LoadTimeSeries(const std::string& path, const ChannelMap* map,
                          const ApplyOptions& options) {
  const FileKind kind = DetectFileKind(path);
  if (kind == FileKind::kDirectory || kind == FileKind::kYaml || kind == FileKind::kJson ||
      kind == FileKind::kHtml) {
    throw InputError(
        SourceMark{path, 0, 0}, "",
        fmt::format("is {}; expected a time-series file (HDF5 or CSV)", DescribeFileKind(kind)));
  }
  if (IsHdf5File(path)) {
    TimeSeries raw = ReadTimeSeriesHdf5(path);
    if (map != nullptr) return ApplyChannelMap(*map, raw, path, options);
    CheckTimeAndNan(raw, path, options, nullptr);
    return raw;
  }
  const CsvTable table = CsvTable::ReadFile(path);
  if (map != nullptr) return ApplyChannelMap(*map, table, options);
  // emaphm format: "name [unit]" headers, first column time.
  TimeSeries ts;
  std::string name, unit;
  if (table.columns() == 0) throw InputError(SourceMark{path, 1, 1}, "", "no columns");
  SplitNameUnit(table.header()[0], &name, &unit);
  if (name != "time") {
    throw InputError(SourceMark{path, 0, 0}, table.header()[0],
                     "first column must be time (or give a channel map)");
  }
  ts.time() = table.NumericColumn(std::size_t{0});
  if (!unit.empty()) {
    for (double& v : ts.time()) v = ToSi(v, unit);
  }
  for (std::size_t c = 1; c < table.columns(); ++c) {
    SplitNameUnit(table.header()[c], &name, &unit);
    ts.Add(name, unit.empty() ? "1" : unit, "", table.NumericColumn(c));
  }
  for (const auto& line : table.comments()) {
    const std::size_t colon = line.find(": ");
    if (colon != std::string::npos) ts.metadata()[line.substr(0, colon)] = line.substr(colon + 2);
  }
  CheckTimeAndNan(ts, path, options, &table);
  return ts;
}

void RequireChannel(TimeSeries& ts, std::string_view name, std::string_view si_unit,
                    const std::string& file) {
  Channel* c = ts.Find(name);
  if (c == nullptr) throw InputError(SourceMark{file, 0, 0}, std::string(name), "missing channel");
  if (c->unit == si_unit) return;
  if (!SameDimension(c->unit, si_unit)) {
    throw InputError(SourceMark{file, 0, 0}, std::string(name),
                     fmt::format("channel is in '{}' but '{}' (or a unit of the same dimension) is "
                                 "required",
                                 c->unit, si_unit));
  }
  ConvertToSi(*c, c->unit);
}

}  // namespace emaphm::io
