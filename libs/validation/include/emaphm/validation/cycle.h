#pragma once
// One motion cycle of a position-controlled actuator on a test rig (recorded or simulated),
// and its segmentation into extension, dwell and retraction.
//
// A RigCycle is the unit that data-driven and model-based rig detectors work on. It is built
// from a TimeSeries carrying the project channels (SI units):
//   cmd.position [m]              commanded ram position
//   test.sensor.ram_position [m]  measured ram position
//   test.sensor.bus_current [A]   drive current (Hall-effect sensor)
//   cmd.load [N]                  commanded external load (constant within a cycle)
// and the metadata keys "source" (file), "first_line" (file line of the first sample),
// "condition" (e.g. "normal", "spalling6"), "run" and "cycle".

#include <cstddef>
#include <string>
#include <vector>

#include "emaphm/core/time_series.h"

namespace emaphm::validation {

struct RigCycle {
  std::string source;             ///< file the cycle came from (for messages)
  int first_line = 0;             ///< 1-based file line of the cycle's first sample (0 = unknown)
  std::string condition;          ///< health condition label ("normal", "lackLubrication1", ...)
  int run = 0;                    ///< test repetition
  int cycle = 0;                  ///< cycle id within the source
  double load = 0.0;              ///< external load [N] (sign as recorded)
  std::vector<double> time;       ///< [s]
  std::vector<double> set_point;  ///< commanded position [m]
  std::vector<double> position;   ///< measured position [m]
  std::vector<double> current;    ///< drive current [A]

  [[nodiscard]] std::size_t size() const { return time.size(); }
  /// "file:line" of sample k, for messages.
  [[nodiscard]] std::string Where(std::size_t k = 0) const;
};

/// Builds a RigCycle from a TimeSeries with the channels and metadata listed above. Throws
/// InputError (naming the source) when a channel is missing or the load is not constant.
[[nodiscard]] RigCycle RigCycleFromTimeSeries(const TimeSeries& ts);

/// Sample index ranges [begin, end) of the three phases of a cycle.
struct CycleSegments {
  std::size_t extension_begin = 0, extension_end = 0;
  std::size_t dwell_begin = 0, dwell_end = 0;
  std::size_t retraction_begin = 0, retraction_end = 0;
};

struct SegmentationOptions {
  /// A sample belongs to a movement when |d set_point / dt| exceeds this fraction of the
  /// cycle's peak set-point speed.
  double speed_fraction = 0.2;
  /// Minimum duration of each of extension, dwell and retraction [s].
  double min_movement_duration = 1.0;
  double min_dwell_duration = 0.5;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Splits a cycle by the commanded velocity: extension = the first run of samples moving in
/// +x, dwell = the following samples at rest, retraction = the next run moving in -x.
/// Throws InputError "cycle too short to segment" (naming the file and line of the cycle) when
/// a phase is missing or shorter than the minimum duration, or when time is not increasing.
[[nodiscard]] CycleSegments SegmentCycle(const RigCycle& cycle,
                                         const SegmentationOptions& options = {});

}  // namespace emaphm::validation
