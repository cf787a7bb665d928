#include "emaphm/twin/transfer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/twin/rig_sim.h"
#include "emaphm/validation/cranfield_labels.h"
#include "emaphm/validation/features.h"
#include "run_list.h"

namespace emaphm::twin {
namespace {

struct MeanStd {
  double mean = 0.0, std = 0.0;
  int n = 0;
};

MeanStd Stats(const std::vector<validation::CycleRecord>& records, const std::string& condition,
              double load, std::size_t feature, const std::vector<int>* runs) {
  MeanStd m;
  double s2 = 0.0;
  for (const auto& r : records) {
    if (r.condition != condition || std::fabs(r.load - load) > 0.005 * std::fabs(load)) continue;
    if (runs && !Contains(*runs, r.run)) continue;
    ++m.n;
    m.mean += r.features[feature];
    s2 += r.features[feature] * r.features[feature];
  }
  if (m.n == 0) return m;
  m.mean /= m.n;
  m.std = std::sqrt(std::max(0.0, s2 / m.n - m.mean * m.mean));
  return m;
}

}  // namespace

std::vector<std::string> SignatureFeatures() {
  return {"baseline.extension.current.steady", "baseline.retraction.current.steady",
          "baseline.extension.position_error.std", "baseline.retraction.position_error.std",
          "baseline.retraction.position_error.overshoot", "model.friction_current",
          "model.hold_current", "model.load_current", "model.track_a1"};
}

std::vector<SignatureRow> CompareSignatures(const std::vector<validation::CycleRecord>& real,
                                            const std::vector<validation::CycleRecord>& simulated,
                                            const std::vector<int>& train_runs) {
  const auto names = validation::CycleFeatureNames();
  std::set<std::string> conditions;
  std::vector<double> loads;
  for (const auto& r : simulated) {
    conditions.insert(r.condition);
    if (std::none_of(loads.begin(), loads.end(), [&](double l) { return std::fabs(l - r.load) < 1e-6; })) loads.push_back(r.load);
  }
  std::sort(loads.begin(), loads.end());
  std::vector<std::string> ordered(conditions.begin(), conditions.end());
  std::sort(ordered.begin(), ordered.end(), validation::RigConditionLess);
  std::vector<SignatureRow> out;
  for (const auto& feature : SignatureFeatures()) {
    const auto f = static_cast<std::size_t>(std::find(names.begin(), names.end(), feature) - names.begin());
    EMAPHM_CHECK(f < names.size(), "signature feature not among the validation features");
    for (const auto& c : ordered) {
      for (double load : loads) {
        const MeanStd healthy = Stats(real, "normal", load, f, &train_runs);
        const MeanStd rf = Stats(real, c, load, f, &train_runs);
        const MeanStd sf = Stats(simulated, c, load, f, nullptr);
        if (healthy.n == 0 || rf.n == 0 || sf.n == 0) continue;
        out.push_back({c, load, feature, rf.mean - healthy.mean, sf.mean - healthy.mean, healthy.std});
      }
    }
  }
  return out;
}

std::string FormatSignatures(const std::vector<SignatureRow>& rows) {
  std::string out;
  std::string feature;
  for (const auto& r : rows) {
    if (r.feature != feature) {
      feature = r.feature;
      out += fmt::format("{} (shift from healthy; healthy std in brackets)\n  {:<18} {:>8} {:>10} {:>10} {:>9}\n",
                         feature, "condition", "load kgf", "real", "twin", "(std)");
    }
    const double unit = feature.find("position_error") != std::string::npos ? 1e3 : 1.0;
    out += fmt::format("  {:<18} {:>8.0f} {:>10.4f} {:>10.4f} {:>9.4f}\n", r.condition, r.load / 9.80665,
                       r.real_shift * unit, r.simulated_shift * unit, r.healthy_std * unit);
  }
  return out + "(current in A, position error in mm)\n";
}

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
                                                          const std::vector<validation::CycleRecord>& healthy,
                                                          const TransferOptions& options) {
  std::vector<validation::CycleRecord> out;
  for (const auto& condition : conditions) {
    if (condition == "normal") continue;
    const RigParams faulty = ApplyRigFault(twin, condition, options.physics);
    for (int run : runs) {
      for (double load : loads) {
        std::vector<const validation::CycleRecord*> base;
        for (const auto& h : healthy) {
          if (h.run == run && std::fabs(h.load - load) <= 0.005 * std::fabs(load)) base.push_back(&h);
        }
        if (options.relative_to_healthy && base.empty()) continue;  // no real cycle to carry it
        for (int c = 0; c < options.cycles_per_level; ++c) {
          const std::string name = fmt::format("{}/{}/{:.1f}/{}", condition, run, load, c);
          CycleRequest req{.load = load, .noise = true,
                           .seed = options.seed ^ RandomStream::HashName(name), .run = run,
                           .cycle = c, .condition = condition};
          SimulatedCycle s = SimulateRigCycle(faulty, req);
          s.cycle.source = "twin:" + name;
          validation::CycleRecord record = validation::MakeCycleRecord(s.cycle, {}, {});
          if (options.relative_to_healthy) {
            req.condition = "normal";
            SimulatedCycle h = SimulateRigCycle(twin, req);
            h.cycle.source = s.cycle.source;
            const validation::CycleRecord twin_healthy = validation::MakeCycleRecord(h.cycle, {}, {});
            const validation::CycleRecord& real = *base[static_cast<std::size_t>(c) % base.size()];
            for (std::size_t f = 0; f < record.features.size(); ++f) {
              record.features[f] = real.features[f] + record.features[f] - twin_healthy.features[f];
            }
          }
          out.push_back(std::move(record));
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
      twin, {conditions.begin(), conditions.end()}, options.train_runs, loads, healthy_train, options);
  out.simulated_cycles = static_cast<int>(simulated.size());
  sim_train.insert(sim_train.end(), simulated.begin(), simulated.end());
  out.signatures = CompareSignatures(real_train, simulated, options.train_runs);
  out.simulated = validation::RunRigValidation(sim_train, test, validation);
  out.real = validation::RunRigValidation(real_train, test, validation);
  return out;
}

}  // namespace emaphm::twin
