#include "emaphm/twin/tuning.h"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

struct ParameterSlot {
  const char* name;
  std::function<double&(RigParams&)> ref;
  double lower, upper;
};

std::vector<ParameterSlot> TunedSlots() {
  return {
      {"controller.kp", [](RigParams& p) -> double& { return p.controller.kp; }, 0.5, 50.0},
      {"controller.ki", [](RigParams& p) -> double& { return p.controller.ki; }, 0.0, 500.0},
      {"friction.coulomb_extend", [](RigParams& p) -> double& { return p.friction.coulomb_extend; }, 0.0, 3000.0},
      {"friction.coulomb_retract", [](RigParams& p) -> double& { return p.friction.coulomb_retract; }, 0.0, 3000.0},
      {"friction.load_coefficient", [](RigParams& p) -> double& { return p.friction.load_coefficient; }, 0.0, 1.0},
      {"friction.stroke_slope", [](RigParams& p) -> double& { return p.friction.stroke_slope; }, -300.0, 300.0},
      {"friction.stroke_curvature", [](RigParams& p) -> double& { return p.friction.stroke_curvature; }, -300.0, 300.0},
      {"drive.quiescent_power", [](RigParams& p) -> double& { return p.drive.quiescent_power; }, 0.0, 40.0},
      {"drive.efficiency", [](RigParams& p) -> double& { return p.drive.efficiency; }, 0.3, 1.0},
      {"drive.supply_current_limit", [](RigParams& p) -> double& { return p.drive.supply_current_limit; }, 0.5, 3.0},
      {"screw.stiffness", [](RigParams& p) -> double& { return p.screw.stiffness; }, 1.0e5, 1.0e9},
      {"sensors.current_tau", [](RigParams& p) -> double& { return p.sensors.current_tau; }, 2.0e-3, 0.5},
      {"controller.max_acceleration", [](RigParams& p) -> double& { return p.controller.max_acceleration; }, 0.02, 10.0},
      {"load_train.cell_stiffness", [](RigParams& p) -> double& { return p.load_train.cell_stiffness; }, 0.0, 1.0e8},
      {"load_train.bandwidth", [](RigParams& p) -> double& { return p.load_train.bandwidth; }, 10.0, 2000.0},
  };
}

bool SameLevel(double a, double b) { return std::fabs(a - b) <= 0.005 * std::max(std::fabs(a), std::fabs(b)); }

bool InRuns(int run, const std::vector<int>& runs) {
  return runs.empty() || std::find(runs.begin(), runs.end(), run) != runs.end();
}

// The noise-free traces of the twin at each level, as the residual functor sees them.
class TraceCost {
 public:
  TraceCost(const RigParams& base, std::vector<ParameterSlot> slots, std::vector<double> scale,
            const std::vector<LoadLevelTraces>* levels)
      : base_(base), slots_(std::move(slots)), scale_(std::move(scale)), levels_(levels) {}

  bool operator()(double const* const* q, double* residuals) const {
    RigParams p = base_;
    for (std::size_t j = 0; j < slots_.size(); ++j) slots_[j].ref(p) = q[0][j] * scale_[j];
    std::string error;
    if (!p.IsValid(&error)) return false;
    double* r = residuals;
    for (const auto& level : *levels_) {
      const SimulatedCycle s = SimulateRigCycle(p, {.load = level.load, .noise = false});
      for (std::size_t k = 0; k < level.current.size(); ++k) {
        *r++ = (s.position_error[k] - level.position_error[k]) / level.sigma_position_error;
        *r++ = (s.cycle.current[k] - level.current[k]) / level.sigma_current;
      }
    }
    return true;
  }

 private:
  RigParams base_;
  std::vector<ParameterSlot> slots_;
  std::vector<double> scale_;
  const std::vector<LoadLevelTraces>* levels_;
};

double Sq(double x) { return x * x; }

}  // namespace

void CheckCyclesFitRig(const RigParams& params, const std::vector<validation::RigCycle>& cycles,
                       double tolerance) {
  for (const auto& c : cycles) {
    if (c.size() != static_cast<std::size_t>(params.sensors.samples)) {
      throw InputError(fmt::format("{}: 'time': cycle has {} samples, the rig records {} per cycle",
                                   c.Where(0), c.size(), params.sensors.samples));
    }
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double expected = SetPoint(params.profile, c.time[k]);
      if (!(std::fabs(c.set_point[k] - expected) <= tolerance)) {
        throw InputError(fmt::format(
            "{}: 'set_point': {:g} mm at t = {:g} s is not the trapezoidal profile of the rig "
            "({:g} mm expected)", c.Where(k), c.set_point[k] * 1e3, c.time[k], expected * 1e3));
      }
    }
  }
}

std::vector<LoadLevelTraces> HealthyTraces(const std::vector<validation::RigCycle>& cycles,
                                           const std::vector<int>& runs) {
  std::vector<std::vector<const validation::RigCycle*>> groups;
  std::vector<LoadLevelTraces> levels;
  for (const auto& c : cycles) {
    if (c.condition != "normal" || !InRuns(c.run, runs)) continue;
    auto it = std::find_if(levels.begin(), levels.end(),
                           [&](const LoadLevelTraces& l) { return SameLevel(l.load, c.load); });
    if (it == levels.end()) {
      LoadLevelTraces level;
      level.load = c.load;
      levels.push_back(level);
      groups.emplace_back();
      it = levels.end() - 1;
    }
    groups[static_cast<std::size_t>(it - levels.begin())].push_back(&c);
  }
  for (std::size_t g = 0; g < levels.size(); ++g) {
    auto& l = levels[g];
    const std::size_t n = groups[g].front()->size();
    l.cycles = static_cast<int>(groups[g].size());
    l.position_error.assign(n, 0.0);
    l.current.assign(n, 0.0);
    for (const auto* c : groups[g]) {
      for (std::size_t k = 0; k < n; ++k) {
        l.position_error[k] += (c->set_point[k] - c->position[k]) / l.cycles;
        l.current[k] += c->current[k] / l.cycles;
      }
    }
    double se = 0.0, si = 0.0;
    for (const auto* c : groups[g]) {
      for (std::size_t k = 0; k < n; ++k) {
        se += Sq(c->set_point[k] - c->position[k] - l.position_error[k]);
        si += Sq(c->current[k] - l.current[k]);
      }
    }
    const double dof = static_cast<double>(n) * std::max(1, l.cycles - 1);
    l.sigma_position_error = std::sqrt(se / dof);
    l.sigma_current = std::sqrt(si / dof);
  }
  std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.load < b.load; });
  return levels;
}

std::vector<std::string> TunableParameters() {
  std::vector<std::string> names;
  for (const auto& slot : TunedSlots()) names.emplace_back(slot.name);
  return names;
}

bool TuningOptions::IsValid(std::string* error) const {
  const auto known = TunableParameters();
  for (const auto& name : parameters) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      if (error) *error = fmt::format("unknown tunable parameter '{}'", name);
      return false;
    }
  }
  if (max_iterations < 0) {
    if (error) *error = "max_iterations must be >= 0";
    return false;
  }
  if (!(step > 0.0 && step <= 1e-3)) {
    if (error) *error = fmt::format("step must be in (0, 1e-3] s, got {:g}", step);
    return false;
  }
  return true;
}

TuningSummary TuneRig(const RigParams& start, const std::vector<validation::RigCycle>& cycles,
                      const TuningOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  CheckCyclesFitRig(start, cycles);
  const std::vector<LoadLevelTraces> levels = HealthyTraces(cycles, options.runs);
  if (levels.empty()) throw InputError("no healthy ('normal') cycles of the training runs to tune on");

  RigParams base = start;
  base.step = options.step;
  std::vector<ParameterSlot> slots;
  for (auto& slot : TunedSlots()) {
    const auto& names = options.parameters;
    if (names.empty() || std::find(names.begin(), names.end(), slot.name) != names.end()) {
      slots.push_back(std::move(slot));
    }
  }
  const int n = static_cast<int>(slots.size());
  std::vector<double> scale(n), q(n, 1.0);
  TuningSummary out;
  for (int j = 0; j < n; ++j) {
    const double v = slots[j].ref(base);
    scale[j] = v != 0.0 ? std::fabs(v) : 0.5 * (std::fabs(slots[j].lower) + std::fabs(slots[j].upper));
    q[j] = v / scale[j];
    out.parameters.push_back({slots[j].name, v, v, slots[j].lower, slots[j].upper});
  }
  int residuals = 0;
  for (const auto& l : levels) residuals += 2 * static_cast<int>(l.current.size());

  ceres::NumericDiffOptions diff;
  diff.relative_step_size = 1e-3;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<TraceCost, ceres::CENTRAL>(
      new TraceCost(base, slots, scale, &levels), ceres::TAKE_OWNERSHIP, diff);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(residuals);
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, q.data());
  for (int j = 0; j < n; ++j) {
    problem.SetParameterLowerBound(q.data(), j, slots[j].lower / scale[j]);
    problem.SetParameterUpperBound(q.data(), j, slots[j].upper / scale[j]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  out.params = start;
  for (int j = 0; j < n; ++j) {
    slots[j].ref(out.params) = q[j] * scale[j];
    out.parameters[j].value = q[j] * scale[j];
  }
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.residuals = residuals;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.usable = summary.IsSolutionUsable();
  out.report = summary.BriefReport();
  return out;
}

std::vector<MovementCheck> CheckTwin(const RigParams& params,
                                     const std::vector<validation::RigCycle>& cycles,
                                     const std::vector<int>& train_runs,
                                     const std::vector<int>& test_runs) {
  CheckCyclesFitRig(params, cycles);
  const auto train = HealthyTraces(cycles, train_runs);
  std::vector<MovementCheck> out;
  for (const auto& level : train) {
    const SimulatedCycle sim = SimulateRigCycle(params, {.load = level.load, .noise = false});
    std::vector<const validation::RigCycle*> test;
    for (const auto& c : cycles) {
      if (c.condition == "normal" && InRuns(c.run, test_runs) && SameLevel(c.load, level.load)) test.push_back(&c);
    }
    if (test.empty()) continue;
    const validation::CycleSegments seg = validation::SegmentCycle(*test.front());
    const std::pair<std::size_t, std::size_t> ranges[] = {
        {seg.extension_begin, seg.extension_end}, {seg.dwell_begin, seg.dwell_end},
        {seg.retraction_begin, seg.retraction_end}};
    const char* names[] = {"extension", "dwell", "retraction"};
    for (int m = 0; m < 3; ++m) {
      double te = 0, se = 0, ti = 0, si = 0;
      std::size_t count = 0;
      for (const auto* c : test) {
        for (std::size_t k = ranges[m].first; k < ranges[m].second; ++k) {
          const double e = c->set_point[k] - c->position[k];
          te += Sq(e - sim.position_error[k]);
          se += Sq(e - level.position_error[k]);
          ti += Sq(c->current[k] - sim.cycle.current[k]);
          si += Sq(c->current[k] - level.current[k]);
          ++count;
        }
      }
      const double nn = static_cast<double>(count);
      out.push_back({level.load, names[m], static_cast<int>(test.size()),
                     {std::sqrt(te / nn), std::sqrt(se / nn)}, {std::sqrt(ti / nn), std::sqrt(si / nn)}});
    }
  }
  return out;
}

}  // namespace emaphm::twin
