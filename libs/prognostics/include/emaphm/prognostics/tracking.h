#pragma once
// Tracking a unit through a series of severity measurements (a diagnosis output, recorded data
// or a synthetic trajectory): the prognoser is updated at every measurement and predicts at a
// fixed interval once tracking has started. `emaphm prognose run` and the synthetic evaluation
// both go through Track, so they share one path.

#include <limits>
#include <string>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/prognostics/prognoser.h"

namespace emaphm::prognostics {

/// Severity measurements with their one-sigma uncertainty, in time order.
struct MeasurementSeries {
  std::vector<double> time;   ///< [s]
  std::vector<double> value;  ///< severity
  std::vector<double> sigma;  ///< one standard deviation
  /// Optional measured stress of the interval that ends at each measurement (the mean winding
  /// acceleration factor and |F v| since the previous one); empty = the expected stress.
  std::vector<degradation::Stress> stress;
};

struct TrackingOptions {
  /// [s] when the filter starts from the initial state (the unit's start of life, or the onset
  /// of the progression); NaN = the first measurement's time. Earlier measurements are skipped.
  double initial_time = std::numeric_limits<double>::quiet_NaN();
  /// [s] predict at the first measurement at least this long after the previous prediction
  /// (0 = at every measurement).
  double prediction_interval = 0.0;
  /// Predictions start at the first measurement with time >= start_time at which the filtered
  /// severity mean is >= start_severity (t_P of the metrics).
  double start_time = -std::numeric_limits<double>::infinity();
  double start_severity = 0.0;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct TrackingResult {
  std::vector<RulPrediction> predictions;
  std::vector<FilterEstimate> estimates;  ///< the filter's state at each prediction
  int updates = 0;                        ///< measurements used
  int skipped = 0;                        ///< non-finite, or before the initial time
  int resamplings = 0;
};

/// Initializes `data` at the initial time and runs the series through it. Throws InputError
/// when the initial time is after the last measurement.
[[nodiscard]] TrackingResult Track(const PrognoserModel& model, PrognoserData* data,
                                   const MeasurementSeries& series, const TrackingOptions& options);

/// The channels holding the measurements in a time series (diagnosis output or recorded).
struct MeasurementChannels {
  std::string severity;             ///< e.g. diag.severity.bearing_wear
  std::string sigma;                ///< e.g. diag.severity.bearing_wear.sigma
  std::string winding_temperature;  ///< optional [K]: measured usage for insulation
  std::string ram_power;            ///< optional [W]: measured |F v| for wear
};

/// Reads the measurements from `ts` (channel values as stored; rows with a non-finite severity
/// or sigma are kept and skipped by the filter). With usage channels, each row's stress is the
/// expected one with AF(T_w) and/or |F v| replaced by the measured values. Throws InputError
/// naming `source` and the missing channel.
[[nodiscard]] MeasurementSeries ExtractMeasurements(const TimeSeries& ts,
                                                    const MeasurementChannels& channels,
                                                    const PrognoserModel& model,
                                                    const std::string& source);

/// The predictions as a time series (time = prediction time): prog.rul.q05 ... q95 and
/// prog.rul.median [s], prog.eol.median [s], prog.severity.mean / .sd, prog.log_rate.<k>.
[[nodiscard]] TimeSeries PredictionsToTimeSeries(const TrackingResult& result,
                                                 const PrognoserModel& model);

}  // namespace emaphm::prognostics
