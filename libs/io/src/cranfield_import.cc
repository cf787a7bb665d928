#include "emaphm/io/cranfield_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"
#include "emaphm/io/csv.h"

namespace emaphm::io {
namespace {

constexpr std::string_view kBundledMap = R"(channel_map:
  time: {column: time, unit: s}
  channels:
    cmd.position: {column: set_point, unit: mm}
    test.sensor.ram_position:
      combine: {set_point: 1.0, position_error: -1.0}
      unit: mm
    test.control.position_error: {column: position_error, unit: mm}
    test.sensor.bus_current: {column: current, unit: A}
    cmd.load: {column: load, unit: kgf}
)";

int IntegerCell(const CsvTable& t, std::size_t row, int col) {
  const double v = t.Number(row, std::size_t(col));
  if (!(v == std::floor(v)) || std::abs(v) > 1e9) {
    throw InputError(t.MarkOf(row, std::size_t(col)), t.header()[std::size_t(col)],
                     fmt::format("expected an integer, got '{}'", t.Cell(row, std::size_t(col))));
  }
  return int(v);
}

}  // namespace

std::string_view CranfieldChannelMapYaml() { return kBundledMap; }

ChannelMap CranfieldChannelMap() {
  const yaml::Node root = yaml::Node::LoadString(std::string(kBundledMap), "<bundled cranfield map>");
  return ChannelMap::FromYaml(root.Child("channel_map"));
}

RecordedCyclesFile ReadCranfieldFile(const std::string& path, const ChannelMap* map) {
  RecordedCyclesFile out;
  out.path = path;
  out.condition = std::filesystem::path(path).stem().string();
  const ChannelMap bundled = map == nullptr ? CranfieldChannelMap() : ChannelMap{};
  const ChannelMap& m = map == nullptr ? bundled : *map;
  const CsvTable table = CsvTable::ReadFile(path);
  if (table.rows() == 0) throw InputError(SourceMark{path, 1, 0}, "", "no data rows");
  const int c_group = table.RequireColumn("group");
  const int c_run = table.RequireColumn("run");
  const int c_stage = table.RequireColumn("fault_type");
  const int c_load = table.RequireColumn("load");
  ApplyOptions apply;
  apply.require_monotonic_time = false;  // time restarts at every cycle; checked per cycle below
  const TimeSeries all = ApplyChannelMap(m, table, apply);

  std::set<int> seen;
  std::size_t begin = 0;
  while (begin < table.rows()) {
    const int group = IntegerCell(table, begin, c_group);
    if (!seen.insert(group).second) {
      throw InputError(table.MarkOf(begin, std::size_t(c_group)), "group",
                       fmt::format("cycle {} reappears after other cycles", group));
    }
    const int run = IntegerCell(table, begin, c_run);
    const int stage = IntegerCell(table, begin, c_stage);
    const double load = table.Number(begin, std::size_t(c_load));
    std::size_t end = begin + 1;
    while (end < table.rows() && IntegerCell(table, end, c_group) == group) {
      if (IntegerCell(table, end, c_run) != run) {
        throw InputError(table.MarkOf(end, std::size_t(c_run)), "run",
                         fmt::format("run changes within cycle {}", group));
      }
      if (IntegerCell(table, end, c_stage) != stage) {
        throw InputError(table.MarkOf(end, std::size_t(c_stage)), "fault_type",
                         fmt::format("fault_type changes within cycle {}", group));
      }
      if (table.Number(end, std::size_t(c_load)) != load) {
        throw InputError(table.MarkOf(end, std::size_t(c_load)), "load",
                         fmt::format("load changes within cycle {}", group));
      }
      if (!(all.time()[end] > all.time()[end - 1])) {
        throw InputError(SourceMark{path, table.line_of_row(end), 0}, m.time_column,
                         fmt::format("time does not increase within cycle {}", group));
      }
      ++end;
    }
    TimeSeries ts;
    ts.Reserve(end - begin);
    ts.time().assign(all.time().begin() + std::ptrdiff_t(begin), all.time().begin() + std::ptrdiff_t(end));
    for (const Channel& ch : all.channels()) {
      ts.Add(ch.name, ch.unit, ch.description,
             std::vector<double>(ch.values.begin() + std::ptrdiff_t(begin),
                                 ch.values.begin() + std::ptrdiff_t(end)));
    }
    ts.metadata()["source"] = path;
    ts.metadata()["first_line"] = std::to_string(table.line_of_row(begin));
    ts.metadata()["condition"] = out.condition;
    ts.metadata()["run"] = std::to_string(run);
    ts.metadata()["cycle"] = std::to_string(group);
    ts.metadata()["fault_stage"] = std::to_string(stage);
    out.cycles.push_back(std::move(ts));
    begin = end;
  }
  return out;
}

std::vector<std::string> ListCranfieldFiles(const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    throw InputError(SourceMark{directory, 0, 0}, "", "not a directory");
  }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(directory, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".csv") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(SourceMark{directory, 0, 0}, "", "no .csv files in directory");
  return files;
}

}  // namespace emaphm::io
