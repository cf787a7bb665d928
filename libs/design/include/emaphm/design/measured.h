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
//
// A prognostics evaluation (emaphm prognose evaluate --scenario RTF.yaml --json, schema
// emaphm.prognostics.evaluation/1) whose run-to-failure scenario names its design algorithm
// (`design_algorithm:`) gives, for that prognostic algorithm, the probability of a timely
// warning P_w (warning lead >= the scenario's required lead L_rtf) and the median lead L_med.
// The run-to-failure time base is the scenario's own (often accelerated), so the lead time is
// carried over as a fraction of the requirement:
//   pd_t = P_w,   L_t = (L_med / L_rtf) * L_req   (L_req the coverage analysis' required lead)
// and the coverage effectiveness pd_t min(1, L_t / L_req) = P_w min(1, L_med / L_rtf).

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

/// One prognostic algorithm measured by simulated run-to-failure trajectories.
struct MeasuredPrognostic {
  std::string id;
  std::string source;               ///< the evaluation JSON
  int64_t runs = 0;                 ///< trajectories
  double timely_probability = 0.0;  ///< P_w
  double lead_median_s = 0.0;       ///< [s] L_med, in the scenario's time base
  double required_lead_s = 0.0;     ///< [s] L_rtf
};

struct MeasuredFigures {
  std::string source;  ///< the file(s) read, comma-separated
  std::vector<MeasuredMode> modes;
  std::vector<MeasuredAlgorithm> algorithms;
  std::vector<MeasuredPrognostic> prognostics;
  bool has_campaign = false;  ///< a campaign summary was read (modes, algorithms, healthy)
  double false_alarm_rate_per_h = 0.0, false_alarm_upper_95_per_h = 0.0, healthy_hours = 0.0;
};

/// Reads a campaign summary JSON or a prognostics evaluation JSON. Throws InputError naming
/// the file and key for another kind of file or a missing or malformed entry.
[[nodiscard]] MeasuredFigures LoadMeasuredFigures(const std::string& path);
/// Reads several (at most one campaign summary; any number of prognostics evaluations, one per
/// prognostic algorithm) into one set of figures.
[[nodiscard]] MeasuredFigures LoadMeasuredFigures(const std::vector<std::string>& paths);

/// The model with the measured pd and pfa of every measured algorithm, and the measured pd and
/// lead time of every measured prognostic algorithm (header comment). Throws InputError for a
/// failure mode or algorithm id the model does not have, or a prognostics evaluation linked to
/// an algorithm that is not prognostic.
[[nodiscard]] CompiledModel ApplyMeasured(CompiledModel model, const MeasuredFigures& figures,
                                          double operating_time_h, double required_lead_time_h);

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
struct MeasuredPrognosticRow {
  std::string id;
  double declared_pd = 0.0, measured_pd = 0.0;            ///< P_w for the measured
  double declared_lead_h = 0.0, measured_lead_h = 0.0;    ///< L_t
  double declared_effectiveness = 0.0, measured_effectiveness = 0.0;  ///< pd min(1, L_t/L_req)
  int64_t runs = 0;
};
struct MeasuredComparison {
  std::vector<MeasuredModeRow> modes;
  std::vector<MeasuredAlgorithmRow> algorithms;
  std::vector<MeasuredPrognosticRow> prognostics;
  double required_lead_time_h = 0.0;
};

/// Declared against measured, per measured failure mode and algorithm.
[[nodiscard]] MeasuredComparison CompareMeasured(const CompiledModel& declared,
                                                 const CompiledModel& measured,
                                                 const MeasuredFigures& figures,
                                                 bool sensors_as_tests,
                                                 double required_lead_time_h);
/// The side-by-side table (a '!' marks a declared value outside the measured interval).
[[nodiscard]] std::string RenderMeasuredComparison(const MeasuredComparison& c,
                                                   const MeasuredFigures& figures);

}  // namespace emaphm::design
