#include "emaphm/validation/cycle.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "emaphm/core/error.h"

namespace emaphm::validation {
namespace {

int MetaInt(const TimeSeries& ts, const std::string& key, const std::string& source) {
  const auto it = ts.metadata().find(key);
  if (it == ts.metadata().end()) return 0;
  try {
    return std::stoi(it->second);
  } catch (const std::exception&) {
    throw InputError(SourceMark{source, 0, 0}, key,
                     fmt::format("expected an integer, got '{}'", it->second));
  }
}

}  // namespace

std::string RigCycle::Where(std::size_t k) const {
  if (first_line <= 0) return source;
  return fmt::format("{}:{}", source, first_line + static_cast<int>(k));
}

RigCycle RigCycleFromTimeSeries(const TimeSeries& ts) {
  RigCycle c;
  const auto meta = [&](const char* key) {
    const auto it = ts.metadata().find(key);
    return it == ts.metadata().end() ? std::string() : it->second;
  };
  c.source = meta("source");
  c.condition = meta("condition");
  c.first_line = MetaInt(ts, "first_line", c.source);
  c.run = MetaInt(ts, "run", c.source);
  c.cycle = MetaInt(ts, "cycle", c.source);
  const SourceMark mark{c.source, c.first_line, 0};
  const auto channel = [&](const char* name, const char* unit) -> const std::vector<double>& {
    const Channel* ch = ts.Find(name);
    if (ch == nullptr) throw InputError(mark, name, "missing channel");
    if (ch->unit != unit) {
      throw InputError(mark, name, fmt::format("expected unit '{}', got '{}'", unit, ch->unit));
    }
    return ch->values;
  };
  c.time = ts.time();
  c.set_point = channel("cmd.position", "m");
  c.position = channel("test.sensor.ram_position", "m");
  c.current = channel("test.sensor.bus_current", "A");
  const std::vector<double>& load = channel("cmd.load", "N");
  if (load.empty()) throw InputError(mark, "cmd.load", "empty cycle");
  for (std::size_t k = 0; k < load.size(); ++k) {
    if (load[k] != load[0]) {
      throw InputError(SourceMark{c.source, c.first_line > 0 ? c.first_line + int(k) : 0, 0},
                       "cmd.load", "load changes within a cycle");
    }
  }
  c.load = load[0];
  return c;
}

bool SegmentationOptions::IsValid(std::string* error) const {
  if (!(speed_fraction > 0.0 && speed_fraction < 1.0)) {
    if (error != nullptr) *error = "speed_fraction must be in (0, 1)";
    return false;
  }
  if (!(min_movement_duration > 0.0) || !(min_dwell_duration > 0.0)) {
    if (error != nullptr) *error = "minimum durations must be positive";
    return false;
  }
  return true;
}

CycleSegments SegmentCycle(const RigCycle& cycle, const SegmentationOptions& options) {
  std::string why;
  EMAPHM_CHECK(options.IsValid(&why), why);
  const std::size_t n = cycle.size();
  const SourceMark mark{cycle.source, cycle.first_line, 0};
  const auto too_short = [&](const std::string& what) {
    return InputError(mark, "cycle " + std::to_string(cycle.cycle),
                      fmt::format("cycle too short to segment ({} samples): {}", n, what));
  };
  if (n < 5) throw too_short("fewer than 5 samples");
  for (std::size_t k = 1; k < n; ++k) {
    if (!(cycle.time[k] > cycle.time[k - 1])) {
      throw InputError(
          SourceMark{cycle.source, cycle.first_line > 0 ? cycle.first_line + int(k) : 0, 0}, "time",
          "time is not increasing");
    }
  }
  // Central-difference set-point velocity.
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = k + 1 == n ? n - 1 : k + 1;
    v[k] = (cycle.set_point[b] - cycle.set_point[a]) / (cycle.time[b] - cycle.time[a]);
  }
  double vmax = 0.0;
  for (double x : v) vmax = std::max(vmax, std::abs(x));
  if (!(vmax > 0.0)) throw too_short("the set point never moves");
  const double thr = options.speed_fraction * vmax;
  std::size_t k = 0;
  while (k < n && !(v[k] > thr)) ++k;
  CycleSegments s;
  s.extension_begin = k;
  while (k < n && v[k] > thr) ++k;
  s.extension_end = k;
  s.dwell_begin = k;
  while (k < n && std::abs(v[k]) <= thr) ++k;
  s.dwell_end = k;
  s.retraction_begin = k;
  while (k < n && v[k] < -thr) ++k;
  s.retraction_end = k;
  const auto duration = [&](std::size_t b, std::size_t e) {
    return e > b ? cycle.time[e - 1] - cycle.time[b] + (cycle.time[1] - cycle.time[0]) : 0.0;
  };
  if (duration(s.extension_begin, s.extension_end) < options.min_movement_duration) {
    throw too_short("no extension of at least " +
                    fmt::format("{} s", options.min_movement_duration));
  }
  if (duration(s.dwell_begin, s.dwell_end) < options.min_dwell_duration) {
    throw too_short("no dwell of at least " + fmt::format("{} s", options.min_dwell_duration));
  }
  if (duration(s.retraction_begin, s.retraction_end) < options.min_movement_duration) {
    throw too_short("no retraction of at least " +
                    fmt::format("{} s", options.min_movement_duration));
  }
  return s;
}

}  // namespace emaphm::validation
