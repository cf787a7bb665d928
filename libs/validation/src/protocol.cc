#include "protocol.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <span>
#include <tuple>

#include "emaphm/core/error.h"
#include "emaphm/core/units.h"
#include "emaphm/monitor/threshold.h"

namespace emaphm::validation {

namespace {
constexpr std::size_t kMaxComponents = 4;
}  // namespace

std::vector<MonitorSpec> MonitorSpecs(
    const ValidationOptions& options,
    std::vector<std::unique_ptr<monitor::FeatureDetector>>* detectors) {
  const std::vector<FeatureGroup> groups = CycleFeatureGroups(options.features);
  std::vector<int> baseline, model, all;
  for (std::size_t j = 0; j < groups.size(); ++j) {
    all.push_back(int(j));
    if (groups[j] == FeatureGroup::kBaseline) baseline.push_back(int(j));
    if (groups[j] == FeatureGroup::kModel) model.push_back(int(j));
  }
  // Feature-level fusion: the rig model's estimates and residuals with the data-driven ripple
  // RMS of current and position error in each movement (a raceway defect's impacts).
  std::vector<int> fusion = model;
  const std::vector<std::string> names = CycleFeatureNames(options.features);
  for (const char* m : {"extension", "retraction"}) {
    for (const char* signal : {"current", "position_error"}) {
      const std::string n = std::string("profile.") + m + "." + signal + ".ripple";
      fusion.push_back(int(std::find(names.begin(), names.end(), n) - names.begin()));
    }
  }
  if (detectors != nullptr) {
    detectors->clear();
    detectors->push_back(std::make_unique<monitor::PcaDetector>(baseline, false, options.pca));
    detectors->push_back(
        std::make_unique<monitor::MahalanobisDetector>(model, options.mahalanobis_shrinkage));
    detectors->push_back(std::make_unique<monitor::PcaDetector>(all, true, options.pca));
    detectors->push_back(
        std::make_unique<monitor::MahalanobisDetector>(fusion, options.fusion_shrinkage));
  }
  const std::size_t nb = baseline.size(), na = all.size();
  return {
      {{"baseline_T2", fmt::format("published baseline: PCA on {} features, Hotelling T^2", nb)},
       {{0, 0}},
       baseline,
       false},
      {{"baseline_Q", fmt::format("published baseline: PCA on {} features, Q (SPE)", nb)},
       {{0, 1}},
       baseline,
       false},
      {{"baseline_T2_Q", "published baseline, alarm on T^2 or Q"},
       {{0, 0}, {0, 1}},
       baseline,
       false},
      {{"rig_model", "reduced-order rig model parameters, load-conditioned Mahalanobis"},
       {{1, 0}},
       all,
       true},
      {{"conditioned_pca", fmt::format("load-conditioned PCA on all {} features, T^2 or Q", na)},
       {{2, 0}, {2, 1}},
       all,
       true},
      {{"fused", fmt::format("feature-level fusion: rig-model estimates and {} data-driven "
                             "ripple features, load-conditioned Mahalanobis",
                             fusion.size() - model.size())},
       {{3, 0}},
       all,
       true},
      {{"fused_adaptive", "fused against a drift-following healthy reference"},
       {{3, 0}},
       all,
       true,
       true},
  };
}

Protocol::Protocol(const ValidationOptions& options, std::map<RigFault, int> max_stage)
    : options_(options), max_stage_(std::move(max_stage)) {
  specs_ = MonitorSpecs(options, &prototypes_);
  for (const MonitorSpec& s : specs_) {
    EMAPHM_CHECK(s.components.size() <= kMaxComponents, "too many fused statistics");
  }
}

Protocol::Matrices Protocol::Assemble(const std::vector<const CycleRecord*>& rows) {
  Matrices m;
  const Eigen::Index d = rows.empty() ? 0 : Eigen::Index(rows[0]->features.size());
  m.x.resize(Eigen::Index(rows.size()), d);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EMAPHM_CHECK(Eigen::Index(rows[i]->features.size()) == d, "feature count differs");
    for (Eigen::Index j = 0; j < d; ++j)
      m.x(Eigen::Index(i), j) = rows[i]->features[std::size_t(j)];
    m.load.push_back(rows[i]->load);
    m.run.push_back(rows[i]->run);
  }
  return m;
}

void Protocol::Train(const std::vector<const CycleRecord*>& train) {
  std::vector<const CycleRecord*> healthy, faulty;
  for (const CycleRecord* r : train) (r->fault == RigFault::kNone ? healthy : faulty).push_back(r);
  std::set<int> runs;
  for (const CycleRecord* r : healthy) runs.insert(r->run);
  if (runs.size() < 2) {
    throw InputError(fmt::format(
        "training data need healthy ('normal') cycles from at least 2 runs to set thresholds "
        "on held-out runs; found {} run(s)",
        runs.size()));
  }
  const Matrices h = Assemble(healthy);
  fitted_.clear();
  std::vector<Eigen::MatrixXd> held_out;
  for (const auto& p : prototypes_) {
    held_out.push_back(monitor::LeaveOneGroupOutStatistics(*p, h.x, h.load, h.run));
    fitted_.push_back(p->Clone());
    fitted_.back()->Fit(h.x, h.load);
  }
  thresholds_.assign(specs_.size(), {});
  conditioning_.clear();
  classifiers_.assign(specs_.size(), {});
  const Matrices f = Assemble(faulty);
  const std::vector<Eigen::MatrixXd> fault_stats = EvaluateDetectors(f);
  const double far = options_.false_alarm_fraction;
  for (std::size_t m = 0; m < specs_.size(); ++m) {
    const MonitorSpec& spec = specs_[m];
    std::vector<double>& tau = thresholds_[m];
    for (const auto& [d, s] : spec.components) {
      const Eigen::VectorXd col = held_out[std::size_t(d)].col(s);
      tau.push_back(monitor::ThresholdForFalseAlarmFraction(
          std::vector<double>(col.begin(), col.end()), far));
    }
    std::vector<double> fused;
    for (Eigen::Index i = 0; i < h.x.rows(); ++i) fused.push_back(Fused(m, held_out, i));
    tau.push_back(monitor::ThresholdForFalseAlarmFraction(fused, far));

    monitor::LoadConditioning cond(spec.isolation_conditioned);
    cond.Fit(monitor::SelectColumns(h.x, spec.isolation_columns), h.load);
    conditioning_.push_back(cond);
    if (faulty.empty()) continue;
    const Eigen::MatrixXd r =
        cond.Residuals(monitor::SelectColumns(f.x, spec.isolation_columns), f.load);
    std::vector<bool> detected(faulty.size());
    for (std::size_t i = 0; i < faulty.size(); ++i) {
      detected[i] = Fused(m, fault_stats, Eigen::Index(i)) > tau.back();
    }
    TrainClassifiers(m, faulty, r, detected);
  }
  reference_.Fit(h.x, h.load, options_.adaptation);
}

void Protocol::TrainClassifiers(std::size_t m, const std::vector<const CycleRecord*>& faulty,
                                const Eigen::MatrixXd& residuals,
                                const std::vector<bool>& detected) {
  for (int part = 0; part < 3; ++part) {  // all, low severity, high severity
    std::vector<int> rows, labels;
    std::map<int, int> detected_per_class;
    std::vector<int> candidates;
    for (std::size_t i = 0; i < faulty.size(); ++i) {
      if (part == 1 && !IsLow(*faulty[i])) continue;
      if (part == 2 && IsLow(*faulty[i])) continue;
      candidates.push_back(int(i));
      if (detected[i]) detected_per_class[int(faulty[i]->fault)]++;
    }
    for (int i : candidates) {
      const int c = int(faulty[std::size_t(i)]->fault);
      // Train on detected cycles; a class with none detected falls back to all its cycles.
      if (detected[std::size_t(i)] || detected_per_class[c] == 0) {
        rows.push_back(i);
        labels.push_back(c);
      }
    }
    if (rows.empty()) continue;
    classifiers_[m][std::size_t(part)].Fit(residuals(rows, Eigen::all), labels,
                                           options_.classifier);
  }
}

void Protocol::Evaluate(const std::vector<const CycleRecord*>& test,
                        std::vector<MonitorResult>* results) const {
  if (test.empty()) return;
  const Matrices t = Assemble(test);
  const std::vector<Eigen::MatrixXd> stats = EvaluateDetectors(t);
  for (std::size_t m = 0; m < specs_.size(); ++m) {
    MonitorResult& res = (*results)[m];
    res.thresholds = thresholds_[m];
    const Eigen::MatrixXd r = conditioning_[m].Residuals(
        monitor::SelectColumns(t.x, specs_[m].isolation_columns), t.load);
    const auto& classifiers = classifiers_[m];
    const std::vector<double> f = MonitorValues(m, test, t, stats);
    for (std::size_t i = 0; i < test.size(); ++i) {
      const CycleRecord& rec = *test[i];
      const bool alarm = f[i] > 1.0;
      const long load_kgf = std::lround(rec.load / units::kStandardGravity);
      res.cycles[rec.condition]++;
      res.cycles_by_load[rec.condition][load_kgf]++;
      if (alarm) {
        res.detected[rec.condition]++;
        res.detected_by_load[rec.condition][load_kgf]++;
      }
      if (rec.fault == RigFault::kNone) {
        res.healthy_cycles++;
        if (alarm) res.false_alarms++;
        continue;
      }
      if (!alarm) continue;
      const int truth = int(rec.fault);
      const Eigen::VectorXd ri = r.row(Eigen::Index(i)).transpose();
      if (classifiers[0].fitted()) res.confusion[truth][classifiers[0].Predict(ri)]++;
      if (!IsLow(rec) && classifiers[1].fitted()) {
        res.transfer_low_to_high[truth][classifiers[1].Predict(ri)]++;
      }
      if (IsLow(rec) && classifiers[2].fitted()) {
        res.transfer_high_to_low[truth][classifiers[2].Predict(ri)]++;
      }
    }
  }
}

std::vector<double> Protocol::MonitorValues(std::size_t m,
                                            const std::vector<const CycleRecord*>& test,
                                            const Matrices& t,
                                            const std::vector<Eigen::MatrixXd>& stats) const {
  const double tau = thresholds_[m].back();
  std::vector<double> f(test.size());
  if (!specs_[m].adaptive) {
    for (std::size_t i = 0; i < test.size(); ++i) f[i] = Fused(m, stats, Eigen::Index(i)) / tau;
    return f;
  }
  // One stream per source file, in time order; each starts from the trained reference.
  std::vector<std::size_t> order(test.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const CycleRecord &x = *test[a], &y = *test[b];
    return std::tie(x.source, x.run, x.cycle) < std::tie(y.source, y.run, y.cycle);
  });
  monitor::AdaptiveReference reference = reference_;
  std::vector<Eigen::MatrixXd> row_stats(fitted_.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    if (k > 0 && test[order[k - 1]]->source != test[i]->source) reference.Reset();
    const Eigen::RowVectorXd x = t.x.row(Eigen::Index(i));
    const Eigen::MatrixXd corrected = reference.Corrected(x, t.load[i]);
    for (const auto& [d, s] : specs_[m].components) {
      row_stats[std::size_t(d)] = fitted_[std::size_t(d)]->Evaluate(corrected, {t.load[i]});
    }
    f[i] = Fused(m, row_stats, 0) / tau;
    reference.Update(x, t.load[i], f[i]);
  }
  return f;
}

bool Protocol::IsLow(const CycleRecord& r) const {
  const auto it = max_stage_.find(r.fault);
  const int max_stage = it == max_stage_.end() ? 1 : it->second;
  return r.stage <= (max_stage + 1) / 2;
}

std::vector<Eigen::MatrixXd> Protocol::EvaluateDetectors(const Matrices& m) const {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& d : fitted_) {
    out.push_back(m.x.rows() > 0 ? d->Evaluate(m.x, m.load)
                                 : Eigen::MatrixXd(0, Eigen::Index(d->statistic_names().size())));
  }
  return out;
}

double Protocol::Fused(std::size_t m, const std::vector<Eigen::MatrixXd>& stats,
                       Eigen::Index i) const {
  const MonitorSpec& spec = specs_[m];
  std::array<double, kMaxComponents> s{};
  const std::size_t n = spec.components.size();
  for (std::size_t c = 0; c < n; ++c) {
    const auto [d, k] = spec.components[c];
    s[c] = stats[std::size_t(d)](i, k);
  }
  return monitor::FusedStatistic(std::span<const double>(s.data(), n),
                                 std::span<const double>(thresholds_[m].data(), n));
}

}  // namespace emaphm::validation
