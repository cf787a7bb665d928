#pragma once
// The section registry. A section type is one self-contained file (section_<kind>.cc) holding
// a recogniser (does this input belong to me, as the primary file or as a companion?) and a
// builder (key figures, tables and Vega-Lite figures from the data). registry.cc lists the
// types in report order; adding a section is a new file plus one line there (docs/report.md).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/report/report.h"

namespace emaphm::report {

/// One input file, read once: a time series (HDF5 or CSV) or a JSON document.
struct Input {
  std::string path;  ///< as given on the command line
  bool is_series = false;
  TimeSeries series;
  nlohmann::json json;
};

/// Reads `path` (HDF5 by signature, else JSON if it starts with '{' or '[', else CSV).
/// Throws InputError naming the file when it cannot be read or parsed.
[[nodiscard]] Input LoadInput(const std::string& path);

enum class Status { kInfo, kOk, kFail };

struct KeyFigure {
  KeyFigure(std::string l, std::string v, Status s = Status::kInfo, std::string t = {})
      : label(std::move(l)), value(std::move(v)), status(s), target(std::move(t)) {}
  std::string label;
  std::string value;
  Status status = Status::kInfo;
  std::string target;  ///< what it is compared with, for ok/fail ("<= 5 %")
};

struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct Figure {
  std::string slug;  ///< short name for the SVG file
  std::string title;
  std::string caption;  ///< what is shown, how it was reduced (decimation) and read
  nlohmann::json spec;  ///< Vega-Lite
};

struct Section {
  std::string kind;  ///< SectionType::kind
  std::string title;
  std::vector<std::string> files;  ///< inputs it used, primary first
  std::vector<KeyFigure> key;
  std::vector<Table> tables;
  std::vector<Figure> figures;
  std::vector<std::string> notes;  ///< what could not be shown, and why
};

/// How an input relates to a section type.
enum class Role { kNone, kPrimary, kCompanion };

/// Inputs plus which of them a section has already used (companions are used once).
struct BuildContext {
  const std::vector<Input>& inputs;
  std::vector<bool>& used;
  const ReportOptions& options;
};

struct SectionType {
  const char* kind;   ///< "simulation", "diagnosis", ...
  const char* label;  ///< what an input of this kind is, for messages
  /// kPrimary: builds a section of its own; kCompanion: only used by another input's section
  /// of this type, or by itself when no primary input claims it.
  Role (*recognise)(const Input& input);
  /// Builds the section for inputs[index], marking the companions it uses in ctx.used.
  Section (*build)(const BuildContext& ctx, std::size_t index);
};

/// Every section type, in report order.
[[nodiscard]] const std::vector<const SectionType*>& SectionTypes();

extern const SectionType kSimulationSection;
extern const SectionType kSimulationSummarySection;
extern const SectionType kDiagnosisSection;
extern const SectionType kEvaluationSection;
extern const SectionType kDesignSection;
extern const SectionType kPrognosticsSection;
extern const SectionType kPrognosticsEvaluationSection;
extern const SectionType kRigValidationSection;
extern const SectionType kCampaignSection;
extern const SectionType kTwinSection;

/// True for a per-window output of `emaphm diagnose run` (metadata content).
[[nodiscard]] bool IsDiagnosisSeries(const TimeSeries& ts);
/// True for a simulation time series (scenario metadata, not a diagnosis output).
[[nodiscard]] bool IsSimulationSeries(const Input& in);

/// Formatting shared by the sections: `digits` significant digits, "-" for non-finite.
[[nodiscard]] std::string Num(double v, int digits = 4);
/// 100 v with `decimals` decimals and " %".
[[nodiscard]] std::string Percent(double v, int decimals = 1);
/// The JSON value at `key` as a double (NaN when absent, null or not a number).
[[nodiscard]] double NumberAt(const nlohmann::json& j, const char* key);
/// The member `key` of object `j`, or a null value (empty when iterated) when absent.
[[nodiscard]] const nlohmann::json& Child(const nlohmann::json& j, const char* key);
/// The JSON value at `key` as a string ("" when absent or not a string).
[[nodiscard]] std::string StringAt(const nlohmann::json& j, const char* key);

}  // namespace emaphm::report
