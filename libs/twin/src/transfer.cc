#include "emaphm/twin/transfer.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

bool Contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

bool TransferOptions::IsValid(std::string* error) const {
  if (train_runs.empty() || cycles_per_level < 1) {
    if (error) *error = "transfer: train_runs must not be empty and cycles_per_level >= 1";
    return false;
  }
  return physics.IsValid(error);
}

std::vector<validation::CycleRecord> SimulateFaultRecords(const RigParams& twin,
                                                          const std::vector<std::string>& conditions,
                                                          const std::vector<int>& runs,
                                                          const std::vector<double>& loads,
                                                          const TransferOptions& options) {
  std::vector<validation::CycleRecord> out;
  for (const auto& condition : conditions) {
    if (condition == "normal") continue;
    const RigParams faulty = ApplyRigFault(twin, condition, options.physics);
    for (int run : runs) {
      for (double load : loads) {
        for (int c = 0; c < options.cycles_per_level; ++c) {
          const std::string name = fmt::format("{}/{}/{:.1f}/{}", condition, run, load, c);
          CycleRequest req{.load = load, .noise = true,
                           .seed = options.seed ^ RandomStream::HashName(name), .run = run,
                           .cycle = c, .condition = condition};
          SimulatedCycle s = SimulateRigCycle(faulty, req);
          s.cycle.source = "twin:" + name;
          out.push_back(validation::MakeCycleRecord(s.cycle, {}, {}));
        }
      }
    }
  }
  return out;
}

TransferReport RunTransferTest(const RigParams& twin,
                               const std::vector<validation::CycleRecord>& records,
                               const TransferOptions& options,
                               const validation::ValidationOptions& validation) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  std::vector<validation::CycleRecord> healthy_train, real_train, test;
  std::set<std::string> conditions;
  std::vector<double> loads;
  for (const auto& r : records) {
    if (!Contains(options.train_runs, r.run)) {
      test.push_back(r);
      continue;
    }
    real_train.push_back(r);
    conditions.insert(r.condition);
    if (r.condition != "normal") continue;
    healthy_train.push_back(r);
    if (std::none_of(loads.begin(), loads.end(), [&](double l) { return std::fabs(l - r.load) < 1e-6 * std::max(1.0, std::fabs(l)); })) {
      loads.push_back(r.load);
    }
  }
  if (healthy_train.empty()) throw InputError("transfer test: no healthy cycles in the training runs");
  if (test.empty()) throw InputError("transfer test: no cycles outside the training runs to test on");
  std::sort(loads.begin(), loads.end());
  TransferReport out;
  std::vector<validation::CycleRecord> sim_train = healthy_train;
  const auto simulated = SimulateFaultRecords(
      twin, {conditions.begin(), conditions.end()}, options.train_runs, loads, options);
  out.simulated_cycles = static_cast<int>(simulated.size());
  sim_train.insert(sim_train.end(), simulated.begin(), simulated.end());
  out.simulated = validation::RunRigValidation(sim_train, test, validation);
  out.real = validation::RunRigValidation(real_train, test, validation);
  return out;
}

}  // namespace emaphm::twin
