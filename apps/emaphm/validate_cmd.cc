// emaphm validate cranfield: train rig detectors on healthy recorded cycles, set thresholds on
// held-out runs, and report false alarms, detection and isolation side by side
// (docs/validation-cranfield.md).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/core/yaml.h"
#include "emaphm/design/compiled_model.h"
#include "emaphm/twin/rig_params.h"
#include "emaphm/twin/transfer.h"
#include "emaphm/validation/rig_fusion.h"
#include "emaphm/validation/rig_report.h"
#include "emaphm/validation/rig_validation.h"
#include "emaphm/validation/validation_json.h"
#include "fmeca_modes.h"
#include "validate_load.h"

namespace emaphm::cli {
namespace {

struct ValidateCranfieldArgs {
  std::string train_dir;
  std::string test_dir;
  std::string json_path;
  std::string channel_map_path;
  std::string features_csv;
  double false_alarm_rate = 0.10;  ///< --far: fraction of healthy cycles
  double explained_variance = 0.80;
  bool skip_bad_cycles = false;
  bool quiet = false;
  std::string train_faults = "real";  ///< --train-faults real|simulated
  std::string twin_path;              ///< --twin: tuned rig configuration for simulated faults
  std::string train_runs;  ///< --train-runs, e.g. "1-4" (simulated: default 1-4)
  std::string test_runs;   ///< --test-runs, e.g. "5-7"
  bool absolute_faults = false;  ///< --absolute-simulated-faults
  std::string fmeca_path;        ///< --fmeca: design model whose mode rates are the priors
};

// --fmeca MODEL: the FMECA mode rates of the rig's fault types (validation::RigFaultFmecaMode).
std::array<double, validation::kRigFaultClasses> RigModeRates(const std::string& path) {
  const design::CompiledModel model = design::LoadAndCompile(path);
  std::array<double, validation::kRigFaultClasses> rates{};
  for (int a = 0; a < validation::kRigFaultClasses; ++a) {
    const std::string id = validation::RigFaultFmecaMode(validation::RigFault(a));
    const int32_t found = FindFailureMode(model, id);
    if (found < 0) {
      throw InputError(fmt::format("option --fmeca {}: the model has no failure mode '{}' (the "
                                   "rig's {} faults)",
                                   path, id, EnumName(validation::RigFault(a))));
    }
    rates[std::size_t(a)] = model.mode_rate[std::size_t(found)];
  }
  return rates;
}

// --train-faults simulated: the transfer test of the rig twin (docs/validation-cranfield.md).
int RunTransfer(const ValidateCranfieldArgs& args, const validation::ValidationOptions& options,
                const std::vector<validation::CycleRecord>& records) {
  if (args.twin_path.empty()) throw InputError("option --train-faults simulated: needs --twin RIG.yaml");
  if (!args.test_dir.empty()) throw InputError("option --train-faults simulated: --test is not used (the runs outside --train-runs are tested)");
  const twin::RigParams rig = twin::LoadRigParams(args.twin_path);
  twin::TransferOptions transfer;
  if (!args.test_runs.empty()) throw InputError("option --train-faults simulated: --test-runs is not used (the runs outside --train-runs are tested)");
  transfer.train_runs = validation::ParseRunList(
      args.train_runs.empty() ? std::string("1-4") : args.train_runs, "--train-runs");
  transfer.relative_to_healthy = !args.absolute_faults;
  const twin::TransferReport report = twin::RunTransferTest(rig, records, transfer, options);
  nlohmann::json j{{"schema", "emaphm.validation.transfer/1"},
                   {"twin", args.twin_path},
                   {"train_runs", transfer.train_runs},
                   {"relative_to_healthy", transfer.relative_to_healthy},
                   {"simulated_fault_cycles", report.simulated_cycles},
                   {"simulated", validation::ValidationReportToJson(report.simulated)},
                   {"real", validation::ValidationReportToJson(report.real)}};
  nlohmann::json sig = nlohmann::json::array();
  for (const auto& r : report.signatures) {
    sig.push_back({{"condition", r.condition}, {"load_N", JsonNumber(r.load)}, {"feature", r.feature},
                   {"real_shift", JsonNumber(r.real_shift)},
                   {"simulated_shift", JsonNumber(r.simulated_shift)},
                   {"healthy_std", JsonNumber(r.healthy_std)}});
  }
  j["signatures"] = sig;
  if (!args.json_path.empty()) WriteJsonAtomically(args.json_path, j);
  if (!args.quiet && args.json_path != "-") {
    std::printf("Trained on real healthy cycles + %d simulated faulty cycles (twin %s):\n%s\n",
                report.simulated_cycles, args.twin_path.c_str(),
                validation::FormatValidationReport(report.simulated).c_str());
    std::printf("Trained on real healthy + real faulty cycles of the same runs:\n%s\n",
                validation::FormatValidationReport(report.real).c_str());
    std::printf("Fault signatures, recorded vs twin (training runs):\n%s",
                twin::FormatSignatures(report.signatures).c_str());
  }
  return 0;
}

// --train-runs / --test-runs: keep those runs of the training (and test) records; without --test,
// --test-runs moves its runs of the --train files to the test set (a forward-in-time split).
void SelectRunSplit(const ValidateCranfieldArgs& args, std::vector<validation::CycleRecord>* train,
                    std::vector<validation::CycleRecord>* test) {
  std::vector<int> train_runs, test_runs;
  if (!args.train_runs.empty()) train_runs = validation::ParseRunList(args.train_runs, "--train-runs");
  if (!args.test_runs.empty()) test_runs = validation::ParseRunList(args.test_runs, "--test-runs");
  if (args.test_dir.empty() && !test_runs.empty()) {
    for (int r : test_runs) {
      if (std::find(train_runs.begin(), train_runs.end(), r) != train_runs.end()) {
        throw InputError(fmt::format(
            "options --train-runs and --test-runs: run {} is in both (without --test both select "
            "from the --train files)", r));
      }
    }
    if (train_runs.empty()) {
      for (const validation::CycleRecord& c : *train) {
        if (std::find(test_runs.begin(), test_runs.end(), c.run) == test_runs.end() &&
            std::find(train_runs.begin(), train_runs.end(), c.run) == train_runs.end()) {
          train_runs.push_back(c.run);
        }
      }
    }
    *test = validation::SelectRuns(*train, test_runs);
  } else if (!test_runs.empty()) {
    *test = validation::SelectRuns(*test, test_runs);
  }
  if (!train_runs.empty()) *train = validation::SelectRuns(*train, train_runs);
  if (train->empty()) throw InputError("option --train-runs: no training cycles in those runs");
  if (!test_runs.empty() && test->empty()) {
    throw InputError("option --test-runs: no test cycles in those runs");
  }
}

int RunValidateCranfield(const ValidateCranfieldArgs& args) {
  if (!(args.false_alarm_rate > 0.0 && args.false_alarm_rate < 0.5)) {
    throw InputError(fmt::format("option --far: expected a false-alarm rate in (0, 0.5), got {}",
                                 args.false_alarm_rate));
  }
  if (!(args.explained_variance > 0.0 && args.explained_variance <= 1.0)) {
    throw InputError(
        fmt::format("option --explained-variance: expected a fraction in (0, 1], got {}",
                    args.explained_variance));
  }
  validation::ValidationOptions options;
  options.false_alarm_fraction = args.false_alarm_rate;
  options.pca.explained_variance = args.explained_variance;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("invalid option: " + why);
  io::ChannelMap map;
  const io::ChannelMap* map_ptr = nullptr;
  if (!args.channel_map_path.empty()) {
    const yaml::Node root = yaml::Node::LoadFile(args.channel_map_path);
    map = io::ChannelMap::FromYaml(root.Has("channel_map") ? root.Child("channel_map") : root);
    map_ptr = &map;
  }
  LoadedRigCycles train =
      LoadRigCycleDirectory(args.train_dir, map_ptr, args.skip_bad_cycles, options.features);
  LoadedRigCycles test;
  if (!args.test_dir.empty()) {
    test = LoadRigCycleDirectory(args.test_dir, map_ptr, args.skip_bad_cycles, options.features);
  }
  if (train.skipped + test.skipped > 0) {
    std::fprintf(stderr, "emaphm: skipped %d unusable cycle(s) (--skip-bad-cycles):\n%s",
                 train.skipped + test.skipped, (train.skip_log + test.skip_log).c_str());
  }
  if (args.train_faults == "simulated") return RunTransfer(args, options, train.records);
  SelectRunSplit(args, &train.records, &test.records);
  if (!args.features_csv.empty()) {
    WriteFileAtomically(args.features_csv, validation::FormatFeatureTable(
                                               train.records, test.records, options.features));
  }
  const validation::ValidationReport report =
      validation::RunRigValidation(train.records, test.records, options);
  nlohmann::json j = validation::ValidationReportToJson(report);
  std::string knowledge;
  if (!args.fmeca_path.empty()) {
    const validation::RigKnowledgeReport k = validation::FuseRigKnowledge(
        train.records, !test.records.empty(), report, options, RigModeRates(args.fmeca_path));
    j["knowledge_fusion"] = validation::RigKnowledgeToJson(k);
    knowledge = "\n" + validation::FormatRigKnowledge(k);
  }
  j["protocol"]["skipped_cycles"] = train.skipped + test.skipped;
  j["protocol"]["train_dir"] = args.train_dir;
  j["protocol"]["test_dir"] = args.test_dir;
  if (!args.json_path.empty()) WriteJsonAtomically(args.json_path, j);
  if (!args.quiet && args.json_path != "-") {
    std::fputs((validation::FormatValidationReport(report) + knowledge).c_str(), stdout);
  }
  return 0;
}

}  // namespace

void RegisterValidate(CLI::App& app, int& exit_code) {
  CLI::App* validate = app.add_subcommand("validate", "Validate detectors on recorded rig data");
  validate->require_subcommand(1);
  auto args = std::make_shared<ValidateCranfieldArgs>();
  CLI::App* cmd = validate->add_subcommand(
      "cranfield",
      "Train on healthy cycles of the Cranfield linear-actuator data set layout (one CSV per "
      "condition), set thresholds on held-out runs, evaluate on --test or by leave-one-run-out");
  cmd->add_option("--train", args->train_dir, "directory of training CSV files")->required();
  cmd->add_option("--test", args->test_dir,
                  "directory of test CSV files (default: leave-one-run-out over --train)");
  cmd->add_option("--json", args->json_path, "write the results as JSON ('-' = stdout)");
  cmd->add_option("--far", args->false_alarm_rate,
                  "target false-alarm rate for every threshold (default 0.10)");
  cmd->add_option("--explained-variance", args->explained_variance,
                  "PCA: keep components up to this explained-variance fraction (default 0.80)");
  cmd->add_option("--channel-map", args->channel_map_path,
                  "YAML channel map for the CSV columns (default: bundled map)");
  cmd->add_option("--features-csv", args->features_csv,
                  "also write every cycle's features to this CSV (one row per cycle, one named "
                  "column per feature)");
  cmd->add_flag("--skip-bad-cycles", args->skip_bad_cycles,
                "skip cycles that cannot be segmented (counted on stderr) instead of failing");
  cmd->add_flag("-q,--quiet", args->quiet, "do not print the table");
  cmd->add_option("--train-faults", args->train_faults,
                  "faulty training cycles: real (default) or simulated by the tuned twin (--twin); "
                  "simulated trains on --train-runs and tests on the other runs, side by side "
                  "with real faults")
      ->check(CLI::IsMember({"real", "simulated"}));
  cmd->add_option("--twin", args->twin_path, "tuned rig configuration (emaphm twin tune -o)");
  cmd->add_flag("--absolute-simulated-faults", args->absolute_faults,
                "with --train-faults simulated: use the simulated faulty cycles' features as they "
                "are, not as real healthy + (twin faulty - twin healthy)");
  cmd->add_option("--train-runs", args->train_runs,
                  "train on these runs only, e.g. 1-4 or 1,2,3,4 (with --train-faults simulated: "
                  "default 1-4)");
  cmd->add_option("--test-runs", args->test_runs,
                  "test on these runs, e.g. 5-7; without --test they are taken from the --train "
                  "files and must not overlap --train-runs (default there: all other runs)");
  cmd->add_option("--fmeca", args->fmeca_path,
                  "knowledge-level fusion: isolation as a posterior over the fault types, with "
                  "this design model's mode rates as priors (e.g. examples/models/ema-generic.yaml)");
  cmd->callback([args, &exit_code] { exit_code = RunValidateCranfield(*args); });
}

}  // namespace emaphm::cli
