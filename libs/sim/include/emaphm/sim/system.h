#pragma once
// Systems and contexts (Drake-style split of structure and state).
//
// A System is built once and is immutable afterwards: it declares its continuous states (by
// name), its periodic discrete events (digital controllers, sensor samplers) and its outputs
// (logged channels, with units). Everything that changes during a run lives in a Context the
// system creates: time, continuous state x, discrete state, parameters, fault settings and random
// streams. Public methods validate their arguments and call the private Do... methods, so block
// code never re-checks.
//
// Semantics: between event instants the continuous state obeys dx/dt = f(t, x, d, p) with the
// discrete state d held (zero-order hold); at an event instant the events due are applied in
// declaration order, d+ = g_k(t, x, d, p).

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace emaphm::sim {

class Context {
 public:
  virtual ~Context() = default;
  [[nodiscard]] double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  [[nodiscard]] std::vector<double>& continuous_state() { return x_; }
  [[nodiscard]] const std::vector<double>& continuous_state() const { return x_; }
  [[nodiscard]] std::vector<double>& discrete_state() { return d_; }
  [[nodiscard]] const std::vector<double>& discrete_state() const { return d_; }

 private:
  double time_ = 0.0;
  std::vector<double> x_;
  std::vector<double> d_;
};

/// A periodic event fires at t = offset + k * period, k = 0, 1, ...
struct PeriodicEvent {
  std::string name;
  double period = 0.0;  ///< s
  double offset = 0.0;  ///< s
};

/// One logged output channel.
struct OutputInfo {
  std::string name;
  std::string unit;
  std::string description;
};

class System {
 public:
  virtual ~System() = default;
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  [[nodiscard]] int num_continuous_states() const { return static_cast<int>(state_names_.size()); }
  [[nodiscard]] int num_discrete_states() const { return num_discrete_; }
  [[nodiscard]] const std::vector<std::string>& continuous_state_names() const {
    return state_names_;
  }
  [[nodiscard]] const std::vector<PeriodicEvent>& periodic_events() const { return events_; }
  [[nodiscard]] const std::vector<OutputInfo>& outputs() const { return outputs_; }
  /// Index of an output by name, or -1.
  [[nodiscard]] int FindOutput(const std::string& name) const;

  /// A context with the default initial state and parameters, sized for this system.
  [[nodiscard]] std::unique_ptr<Context> CreateDefaultContext() const;

  /// xdot = f(t, x, d, p), with d and p taken from `context` and x given explicitly (so
  /// integrators can evaluate intermediate stages without touching the context).
  void CalcDerivatives(const Context& context, double t, std::span<const double> x,
                       std::span<double> xdot) const;
  /// Applies event `event_index` at the context's time.
  void ApplyEvent(int event_index, Context& context) const;
  /// y = h(t, x, d, p) for every declared output, in declaration order.
  void CalcOutputs(const Context& context, std::span<double> y) const;

  /// Hot-path entry used by integrators after the sizes were validated once.
  void CalcDerivativesUnchecked(const Context& context, double t, const double* x,
                                double* xdot) const {
    DoCalcDerivatives(context, t, x, xdot);
  }
  /// Hot-path entry used by the simulator, whose event schedule holds only declared indices.
  void ApplyEventUnchecked(int event_index, Context& context) const {
    DoApplyEvent(event_index, context);
  }

 protected:
  System() = default;
  /// Declarations, for use in a derived constructor only.
  int DeclareContinuousState(std::string name);
  int DeclareDiscreteStates(int count);
  int DeclarePeriodicEvent(std::string name, double period, double offset = 0.0);
  int DeclareOutput(std::string name, std::string unit, std::string description);

 private:
  [[nodiscard]] virtual std::unique_ptr<Context> DoCreateContext() const = 0;
  virtual void DoCalcDerivatives(const Context& context, double t, const double* x,
                                 double* xdot) const = 0;
  virtual void DoApplyEvent(int event_index, Context& context) const = 0;
  virtual void DoCalcOutputs(const Context& context, double* y) const = 0;

  std::vector<std::string> state_names_;
  int num_discrete_ = 0;
  std::vector<PeriodicEvent> events_;
  std::vector<OutputInfo> outputs_;
};

}  // namespace emaphm::sim
