// `emaphm inspect FILE` (what a time-series file holds: channels with units, samples and rate,
// metadata, per-channel min/max/mean) and `emaphm convert FILE -o OUT` (HDF5 <-> CSV, with
// channel patterns), so outputs can be looked into without extra tools.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/error.h"
#include "emaphm/core/file_kind.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"

namespace emaphm::cli {

namespace {

// An emaphm time-series file (HDF5 or CSV), metadata included.
TimeSeries ReadSeries(const std::string& path) {
  const FileKind kind = DetectFileKind(path);
  if (kind == FileKind::kHdf5) return io::ReadTimeSeriesHdf5(path);
  if (kind == FileKind::kCsv || kind == FileKind::kOther) return io::ReadTimeSeriesCsv(path);
  throw InputError(
      SourceMark{path, 0, 0}, "",
      fmt::format("is {}; expected a time-series file (HDF5 or CSV)", DescribeFileKind(kind)));
}

struct Stats {
  double min = std::numeric_limits<double>::quiet_NaN(), max = min, mean = min;
  std::size_t non_finite = 0;
};

Stats ChannelStats(const std::vector<double>& v) {
  Stats s;
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::size_t n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) {
      ++s.non_finite;
      continue;
    }
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
    ++n;
  }
  if (n > 0) {
    s.min = lo;
    s.max = hi;
    s.mean = sum / static_cast<double>(n);
  }
  return s;
}

// One metadata value on one line: long values (parameter tables as JSON) are shortened.
std::string Brief(const std::string& v) {
  std::string one = v;
  std::replace(one.begin(), one.end(), '\n', ' ');
  if (one.size() <= 100) return one;
  return fmt::format("{}... ({} characters)", one.substr(0, 90), one.size());
}

int RunInspect(const std::string& path, bool full_metadata) {
  const TimeSeries ts = ReadSeries(path);
  const auto& t = ts.time();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::printf("%s: %s time series, %zu channels x %zu samples%s\n", path.c_str(),
              EnumName(DetectFileKind(path)), ts.channels().size(), ts.size(),
              ec ? "" : fmt::format(", {}", FormatBytes(bytes)).c_str());
  if (t.size() >= 2) {
    std::vector<double> dt(t.size() - 1);
    for (std::size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    const double median = dt[dt.size() / 2];
    std::printf("time: %.9g .. %.9g s, %.6g Hz (median step %.6g s)\n", t.front(), t.back(),
                median > 0.0 ? 1.0 / median : 0.0, median);
  }
  std::printf("metadata (%zu):\n", ts.metadata().size());
  for (const auto& [k, v] : ts.metadata()) {
    std::printf("  %s: %s\n", k.c_str(), full_metadata ? v.c_str() : Brief(v).c_str());
  }
  std::size_t width = 7;
  for (const Channel& c : ts.channels()) width = std::max(width, c.name.size());
  std::printf("channels:\n  %-*s %-8s %14s %14s %14s\n", static_cast<int>(width), "name", "unit",
              "min", "max", "mean");
  for (const Channel& c : ts.channels()) {
    const Stats s = ChannelStats(c.values);
    std::printf("  %-*s %-8s %14.6g %14.6g %14.6g%s\n", static_cast<int>(width), c.name.c_str(),
                c.unit.c_str(), s.min, s.max, s.mean,
                s.non_finite ? fmt::format("  ({} non-finite)", s.non_finite).c_str() : "");
  }
  return 0;
}

struct ConvertArgs {
  std::string input, output, format;
  std::vector<std::string> channels;
};

int RunConvert(const ConvertArgs& a) {
  RefuseToOverwriteInput("-o", a.output, {a.input});
  std::string format = a.format;
  if (format.empty()) {
    const std::string ext = std::filesystem::path(a.output).extension().string();
    if (ext == ".h5" || ext == ".hdf5") format = "h5";
    if (ext == ".csv") format = "csv";
  }
  if (format == "hdf5") format = "h5";
  if (format != "h5" && format != "csv") {
    throw InputError(fmt::format(
        "-o {}: cannot tell the format from the extension (use .h5 or .csv, or --format h5|csv)",
        a.output));
  }
  TimeSeries in = ReadSeries(a.input);
  TimeSeries out;
  if (a.channels.empty()) {
    out = std::move(in);
  } else {
    std::vector<std::string> names;
    for (const Channel& c : in.channels()) names.push_back(c.name);
    out.time() = in.time();
    out.metadata() = in.metadata();
    for (const std::string& n : ema::SelectChannels(names, a.channels)) {
      const Channel& c = in.Get(n);
      out.Add(c.name, c.unit, c.description, c.values);
    }
  }
  if (format == "h5") {
    io::WriteTimeSeriesHdf5(a.output, out);
  } else {
    io::WriteTimeSeriesCsv(a.output, out);
  }
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(a.output, ec);
  std::printf("wrote %zu channels x %zu samples (%s) to %s\n", out.channels().size(), out.size(),
              ec ? "size unknown" : FormatBytes(bytes).c_str(), a.output.c_str());
  return 0;
}

}  // namespace

void RegisterInspect(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  auto full = std::make_shared<bool>(false);
  CLI::App* inspect = app.add_subcommand(
      "inspect",
      "Show a time-series file: channels with units, samples, rate, metadata, and "
      "each channel's min, max and mean");
  inspect->add_option("file", *path, "time-series file (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  inspect->add_flag("--full-metadata", *full, "print metadata values in full (not shortened)");
  inspect->callback([path, full, &exit_code] { exit_code = RunInspect(*path, *full); });

  auto ca = std::make_shared<ConvertArgs>();
  CLI::App* convert =
      app.add_subcommand("convert", "Convert a time-series file between HDF5 and CSV");
  convert->add_option("file", ca->input, "time-series file (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  convert->add_option("-o,--output", ca->output, "file to write (.h5 or .csv)")->required();
  convert->add_option("--format", ca->format,
                      "output format: h5 or csv (hdf5 = h5; default: from the -o extension)");
  convert
      ->add_option("--channels", ca->channels,
                   "channel glob patterns to keep, comma separated (default: all)")
      ->delimiter(',');
  convert->callback([ca, &exit_code] { exit_code = RunConvert(*ca); });
}

}  // namespace emaphm::cli
