#pragma once
// Measured detection figures back into the FMECA (`design analyze --measured SUMMARY.json`):
// the campaign summary (emaphm campaign summary --json, kind "emaphm.campaign_summary") gives,
// per failure mode, the measured detection probability with its 95 % interval, per linked
// algorithm the pooled detection probability of its modes, and the false-alarm rate per hour
// of the healthy runs. In the measured model, each measured algorithm t has
//   pd_t  = its measured detection probability
//   pfa_t = 1 - exp(-r t_op)   (r the measured false alarms per hour, t_op the operating time)
// in place of the declared values, so diagnosability (expected detection), coverage (prognostic
// effectiveness pd min(1, L/L_req)) and the trade study (coverage and the false-alarm penalty)
// use them. The comparison sets each mode's declared detection probability
//   P_m = 1 - prod_{t in full signature of m, t effective} (1 - pd_t)
// beside the measured interval and flags the modes where P_m lies outside it.

#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/design/compiled_model.h"

namespace emaphm::design {

struct MeasuredMode {
  std::string id;
  int64_t runs = 0;  ///< scored runs
  double pd = 0.0, lo = 0.0, hi = 1.0;
};

struct MeasuredAlgorithm {
  std::string id;
  int64_t runs = 0;
  double pd = 0.0, lo = 0.0, hi = 1.0;
};

struct MeasuredFigures {
  std::string source;
  std::vector<MeasuredMode> modes;
  std::vector<MeasuredAlgorithm> algorithms;
  double false_alarm_rate_per_h = 0.0, false_alarm_upper_95_per_h = 0.0, healthy_hours = 0.0;
};

/// Reads a campaign summary JSON. Throws InputError naming the file and key for another kind
/// of file or a missing or malformed entry.
[[nodiscard]] MeasuredFigures LoadMeasuredFigures(const std::string& path);

/// The model with the measured pd and pfa of every measured algorithm (header comment). Throws
/// InputError for a failure mode or algorithm id the model does not have.
[[nodiscard]] CompiledModel ApplyMeasured(CompiledModel model, const MeasuredFigures& figures,
                                          double operating_time_h);

struct MeasuredModeRow {
  std::string id;
  double declared = 0.0;  ///< P_m of the declared model
  double measured = 0.0, lo = 0.0, hi = 1.0;
  int64_t runs = 0;
  bool outside = false;   ///< declared outside [lo, hi]
};
struct MeasuredAlgorithmRow {
  std::string id;
  double declared_pd = 0.0, measured_pd = 0.0, declared_pfa = 0.0, measured_pfa = 0.0;
};
struct MeasuredComparison {
  std::vector<MeasuredModeRow> modes;
  std::vector<MeasuredAlgorithmRow> algorithms;
};

/// Declared against measured, per measured failure mode and algorithm.
[[nodiscard]] MeasuredComparison CompareMeasured(const CompiledModel& declared,
                                                 const CompiledModel& measured,
                                                 const MeasuredFigures& figures,
                                                 bool sensors_as_tests);
/// The side-by-side table (a '!' marks a declared value outside the measured interval).
[[nodiscard]] std::string RenderMeasuredComparison(const MeasuredComparison& c,
                                                   const MeasuredFigures& figures);

}  // namespace emaphm::design
