#include "emaphm/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::sim {

int64_t TicksOf(double value, double step) {
  if (!(step > 0.0) || !std::isfinite(value)) return -1;
  const double ratio = value / step;
  const double rounded = std::round(ratio);
  if (std::fabs(ratio - rounded) > 1e-6 * std::max(1.0, std::fabs(ratio))) return -1;
  return static_cast<int64_t>(rounded);
}

bool SimulatorOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!(step > 0.0) || !std::isfinite(step)) return fail("step must be positive");
  if (!(duration > 0.0) || !std::isfinite(duration)) return fail("duration must be positive");
  if (TicksOf(duration, step) < 1) return fail("duration must be an integer multiple of step");
  if (TicksOf(log_period, step) < 1) {
    return fail("logging period must be an integer multiple of the step");
  }
  return integrator.IsValid(error);
}

std::string SimulationSummary::BriefReport() const {
  const char* what = termination == Termination::kFinished    ? "finished"
                     : termination == Termination::kNonFinite ? "stopped (non-finite state)"
                                                               : "stopped (solver failure)";
  std::string s = fmt::format("{} at t = {:.6g} s: {} steps, {} derivative evaluations, {} log "
                              "samples, {:.3f} s wall",
                              what, end_time, steps, derivative_evaluations, log_samples,
                              wall_seconds);
  if (!message.empty()) s += "; " + message;
  return s;
}

Simulator::Simulator(const System& system, Context& context, SimulatorOptions options)
    : system_(system), context_(context), options_(std::move(options)) {
  std::string error;
  EMAPHM_CHECK(options_.IsValid(&error), error);
  integrator_ = MakeIntegrator(system_, options_.integrator);
  for (const auto& e : system_.periodic_events()) {
    const int64_t ticks = TicksOf(e.period, options_.step);
    const int64_t offset = TicksOf(e.offset, options_.step);
    EMAPHM_CHECK(ticks >= 1 && offset >= 0,
                 fmt::format("event '{}' (period {} s, offset {} s) is not on the {} s step grid",
                             e.name, e.period, e.offset, options_.step));
    event_ticks_.push_back(ticks);
    event_offsets_.push_back(offset);
  }
  next_event_.assign(event_ticks_.size(), 0);
  BuildEventSchedule();
  log_ticks_ = TicksOf(options_.log_period, options_.step);
  total_ticks_ = TicksOf(options_.duration, options_.step);
  const auto& outs = system_.outputs();
  if (options_.channels.empty()) {
    for (std::size_t i = 0; i < outs.size(); ++i) logged_.push_back(static_cast<int>(i));
  } else {
    for (const auto& name : options_.channels) {
      const int idx = system_.FindOutput(name);
      EMAPHM_CHECK(idx >= 0, fmt::format("no output named '{}'", name));
      logged_.push_back(idx);
    }
  }
  y_.assign(outs.size(), 0.0);
  if (!options_.keep_log) return;
  const auto n_log = static_cast<std::size_t>(total_ticks_ / log_ticks_ + 1);
  log_.time().assign(n_log, 0.0);
  for (int idx : logged_) {
    const auto& o = outs[static_cast<std::size_t>(idx)];
    log_.Add(o.name, o.unit, o.description, std::vector<double>(n_log, 0.0));
  }
}

void Simulator::BuildEventSchedule() {
  // Past the largest offset, the events due at tick n depend only on n mod L, L = lcm of the
  // periods: tabulate them once (in declaration order) instead of testing every event at every
  // tick. Skipped if L would be too large; Run() then tests the events one by one.
  schedule_period_ = 0;
  schedule_start_.clear();
  schedule_events_.clear();
  max_offset_ = 0;
  int64_t l = 1;
  for (std::size_t e = 0; e < event_ticks_.size(); ++e) {
    l = std::lcm(l, event_ticks_[e]);
    max_offset_ = std::max(max_offset_, event_offsets_[e]);
    if (l > kMaxSchedulePeriod) return;
  }
  schedule_period_ = l;
  schedule_start_.reserve(static_cast<std::size_t>(l) + 1);
  for (int64_t phase = 0; phase < l; ++phase) {
    schedule_start_.push_back(static_cast<int>(schedule_events_.size()));
    for (std::size_t e = 0; e < event_ticks_.size(); ++e) {
      const int64_t k = ((phase - event_offsets_[e]) % event_ticks_[e] + event_ticks_[e]) %
                        event_ticks_[e];
      if (k == 0) schedule_events_.push_back(static_cast<int>(e));
    }
  }
  schedule_start_.push_back(static_cast<int>(schedule_events_.size()));
}

SimulationSummary Simulator::Run(const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationSummary summary;
  const double h = options_.step;
  const int64_t start_tick = TicksOf(context_.time(), h);
  EMAPHM_CHECK(start_tick >= 0, "context time is not on the step grid");
  const std::size_t n_events = event_ticks_.size();
  for (std::size_t e = 0; e < n_events; ++e) {
    // first firing at or after start_tick
    int64_t first = event_offsets_[e];
    if (first < start_tick) {
      first += (start_tick - first + event_ticks_[e] - 1) / event_ticks_[e] * event_ticks_[e];
    }
    next_event_[e] = first;
  }
  const auto& names = system_.continuous_state_names();
  std::vector<double>& x = context_.continuous_state();
  const std::size_t nx = x.size();
  auto& channels = log_.channels();
  std::size_t log_row = 0;
  const std::size_t log_capacity = log_.time().size();
  for (LogObserver* o : observers_) o->OnStart(system_);
  const bool observe = !observers_.empty();
  const std::span<const double> y(y_);
  int64_t rows = 0;
  const int64_t progress_every = std::max<int64_t>(1, total_ticks_ / 100);
  // Tick counters instead of n % period in the loop (a 64-bit division costs tens of cycles,
  // about a tenth of a reduced-fidelity step). Each runs modulo its period.
  const int64_t table_period = std::max<int64_t>(schedule_period_, 1);
  int64_t phase_counter = start_tick % table_period;
  int64_t log_counter = start_tick % log_ticks_;
  int64_t progress_counter = start_tick % progress_every;
  for (int64_t n = start_tick;; ++n) {
    const double t = static_cast<double>(n) * h;
    context_.set_time(t);
    const auto phase = static_cast<std::size_t>(phase_counter);
    if (++phase_counter == table_period) phase_counter = 0;
    const bool log_now = log_counter == 0;
    if (++log_counter == log_ticks_) log_counter = 0;
    const bool progress_now = progress_counter == 0;
    if (++progress_counter == progress_every) progress_counter = 0;
    if (schedule_period_ > 0 && n >= max_offset_) {
      const int end = schedule_start_[phase + 1];
      for (int k = schedule_start_[phase]; k < end; ++k) {
        system_.ApplyEventUnchecked(schedule_events_[static_cast<std::size_t>(k)], context_);
      }
    } else {
      for (std::size_t e = 0; e < n_events; ++e) {
        if (n == next_event_[e]) {
          system_.ApplyEventUnchecked(static_cast<int>(e), context_);
          next_event_[e] += event_ticks_[e];
        }
      }
    }
    if (log_now && (log_row < log_capacity || observe)) {
      system_.CalcOutputs(context_, y_);
      if (log_row < log_capacity) {
        log_.time()[log_row] = t;
        for (std::size_t c = 0; c < logged_.size(); ++c) {
          channels[c].values[log_row] = y_[static_cast<std::size_t>(logged_[c])];
        }
        ++log_row;
      }
      for (LogObserver* o : observers_) o->OnRow(t, y);
      ++rows;
    }
    if (n >= total_ticks_) {
      summary.end_time = t;
      break;
    }
    if (!integrator_->Advance(context_, t, static_cast<double>(n + 1) * h, x.data())) {
      summary.termination = Termination::kSolverFailed;
      summary.message = integrator_->last_error();
      summary.end_time = t;
      break;
    }
    ++summary.steps;
    // x * 0 is 0 for a finite x and NaN otherwise, and NaN survives a sum: one test per step
    // finds any non-finite state (two-wide partial sums, so the chain is half as long), and
    // the first one is looked for only then.
    using V2 = double __attribute__((vector_size(16)));
    V2 partial = {0.0, 0.0};
    std::size_t i2 = 0;
    for (; i2 + 2 <= nx; i2 += 2) {
      V2 pair;
      std::memcpy(&pair, x.data() + i2, sizeof pair);
      partial += pair * 0.0;
    }
    double any_non_finite = partial[0] + partial[1];
    for (; i2 < nx; ++i2) any_non_finite += x[i2] * 0.0;
    bool finite = true;
    for (std::size_t i = 0; std::isnan(any_non_finite) && i < nx; ++i) {
      if (!std::isfinite(x[i])) [[unlikely]] {
        summary.termination = Termination::kNonFinite;
        summary.end_time = static_cast<double>(n + 1) * h;
        summary.message = fmt::format("state '{}' became {} at t = {:.9g} s", names[i], x[i],
                                      summary.end_time);
        finite = false;
        break;
      }
    }
    if (!finite) break;
    if (progress && progress_now) progress(static_cast<double>(n) / total_ticks_);
  }
  context_.set_time(summary.end_time);
  if (log_row < log_capacity) {
    log_.time().resize(log_row);
    for (auto& c : channels) c.values.resize(log_row);
  }
  summary.log_samples = rows;
  summary.derivative_evaluations = integrator_->derivative_evaluations();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (progress) progress(1.0);
  return summary;
}

}  // namespace emaphm::sim
