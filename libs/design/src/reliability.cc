// Reliability of modes, fault paths and the system (docs/design-model.md, "Reliability").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

ReliabilityOptions ReliabilityOptions::FromModel(const ModelSettings& s) {
  ReliabilityOptions o;
  const int n = std::max(1, s.reliability_steps);
  o.times_h.resize(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) o.times_h[k] = s.reliability_horizon_h * k / n;
  return o;
}

bool ReliabilityOptions::IsValid(std::string* error) const {
  if (times_h.empty()) {
    *error = "the time grid is empty";
    return false;
  }
  for (std::size_t k = 0; k < times_h.size(); ++k) {
    if (!(times_h[k] >= 0) || !std::isfinite(times_h[k]) ||
        (k > 0 && !(times_h[k] > times_h[k - 1]))) {
      *error = "the time grid must be finite, >= 0 and strictly increasing";
      return false;
    }
  }
  return true;
}

namespace {

/// Mode hazards H_i(t_k) (returned, i * times + k) and the mode, system and sensor
/// reliabilities on the grid.
std::vector<double> SeriesReliability(const CompiledModel& model, ReliabilityResult* r) {
  const std::size_t nt = r->times_h.size();
  const int32_t nm = model.num_modes;
  std::vector<double> hazard(static_cast<std::size_t>(nm) * nt);
  r->mode_reliability.resize(hazard.size());
  std::vector<double> system_hazard(nt, 0.0);
  for (int32_t i = 0; i < nm; ++i) {
    for (std::size_t k = 0; k < nt; ++k) {
      const double h = ModeHazard(model, i, r->times_h[k]);
      hazard[i * nt + k] = h;
      r->mode_reliability[i * nt + k] = std::exp(-h);
      system_hazard[k] += h;
    }
  }
  r->system.resize(nt);
  r->sensors.resize(nt);
  double sensor_rate = 0.0;
  for (const Sensor& s : model.model.sensors) sensor_rate += s.rate_per_mh * 1e-6;
  for (std::size_t k = 0; k < nt; ++k) {
    r->system[k] = std::exp(-system_hazard[k]);
    r->sensors[k] = std::exp(-sensor_rate * r->times_h[k]);
  }
  return hazard;
}

/// Number of maximal paths: paths(m) = 1 for a leaf, else the sum over its children,
/// saturating at 2^63; summed over the root modes.
uint64_t CountPaths(const CompiledModel& model) {
  constexpr uint64_t kCap = uint64_t{1} << 63;
  std::vector<uint64_t> count(model.num_modes, 0);
  for (auto it = model.mode_topo.rbegin(); it != model.mode_topo.rend(); ++it) {
    const int32_t m = *it;
    if (model.mode_children.degree(m) == 0) {
      count[m] = 1;
      continue;
    }
    uint64_t c = 0;
    for (const int32_t* p = model.mode_children.begin(m); p != model.mode_children.end(m); ++p) {
      c = (kCap - c < count[*p]) ? kCap : c + count[*p];
    }
    count[m] = c;
  }
  uint64_t total = 0;
  for (int32_t m = 0; m < model.num_modes; ++m) {
    if (model.mode_parents.degree(m) == 0)
      total = (kCap - total < count[m]) ? kCap : total + count[m];
  }
  return total;
}

/// Root-to-leaf chains by iterative DFS, carrying the prefix hazard sums (at most max_paths).
void EnumeratePaths(const CompiledModel& model, const std::vector<double>& hazard,
                    std::size_t max_paths, ReliabilityResult* r) {
  const std::size_t nt = r->times_h.size();
  struct Frame {
    int32_t mode;
    int32_t next_child;
  };
  std::vector<Frame> stack;
  std::vector<double> prefix;  // (depth+1) x nt
  for (int32_t root = 0; root < model.num_modes && r->paths.size() < max_paths; ++root) {
    if (model.mode_parents.degree(root) != 0) continue;
    stack.assign(1, Frame{root, 0});
    prefix.assign(hazard.begin() + static_cast<std::ptrdiff_t>(root * nt),
                  hazard.begin() + static_cast<std::ptrdiff_t>((root + 1) * nt));
    while (!stack.empty() && r->paths.size() < max_paths) {
      Frame& top = stack.back();
      const int32_t deg = model.mode_children.degree(top.mode);
      if (deg == 0) {
        FaultPath path;
        path.root_block = model.mode_block[root];
        path.modes.reserve(stack.size());
        for (const Frame& f : stack) path.modes.push_back(f.mode);
        path.reliability.resize(nt);
        const double* h = prefix.data() + (stack.size() - 1) * nt;
        for (std::size_t k = 0; k < nt; ++k) path.reliability[k] = std::exp(-h[k]);
        r->paths.push_back(std::move(path));
      }
      if (top.next_child >= deg) {
        stack.pop_back();
        prefix.resize(stack.size() * nt);
        continue;
      }
      const int32_t child = model.mode_children.begin(top.mode)[top.next_child++];
      const std::size_t base = (stack.size() - 1) * nt;
      prefix.resize(base + 2 * nt);
      for (std::size_t k = 0; k < nt; ++k) {
        prefix[base + nt + k] = prefix[base + k] + hazard[child * nt + k];
      }
      stack.push_back(Frame{child, 0});
    }
  }
}

}  // namespace

ReliabilityResult AnalyzeReliability(const CompiledModel& model,
                                     const ReliabilityOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  ReliabilityResult r;
  r.times_h = options.times_h;
  const std::vector<double> hazard = SeriesReliability(model, &r);
  r.total_paths = CountPaths(model);
  EnumeratePaths(model, hazard, options.max_paths, &r);
  r.paths_truncated = r.paths.size() < r.total_paths;
  std::stable_sort(r.paths.begin(), r.paths.end(), [](const FaultPath& a, const FaultPath& b) {
    return a.root_block < b.root_block;
  });
  return r;
}

}  // namespace emaphm::design
