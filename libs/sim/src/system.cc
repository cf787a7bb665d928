#include "emaphm/sim/system.h"

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::sim {

int System::FindOutput(const std::string& name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::unique_ptr<Context> System::CreateDefaultContext() const {
  auto context = DoCreateContext();
  EMAPHM_CHECK(context != nullptr, "DoCreateContext returned null");
  EMAPHM_CHECK(context->continuous_state().size() == state_names_.size(),
               "context continuous state has the wrong size");
  EMAPHM_CHECK(context->discrete_state().size() == static_cast<std::size_t>(num_discrete_),
               "context discrete state has the wrong size");
  return context;
}

void System::CalcDerivatives(const Context& context, double t, std::span<const double> x,
                             std::span<double> xdot) const {
  EMAPHM_CHECK(x.size() == state_names_.size(), "CalcDerivatives: x has the wrong size");
  EMAPHM_CHECK(xdot.size() == state_names_.size(), "CalcDerivatives: xdot has the wrong size");
  EMAPHM_CHECK(context.discrete_state().size() == static_cast<std::size_t>(num_discrete_),
               "CalcDerivatives: context from another system");
  DoCalcDerivatives(context, t, x.data(), xdot.data());
}

void System::ApplyEvent(int event_index, Context& context) const {
  EMAPHM_CHECK(event_index >= 0 && event_index < static_cast<int>(events_.size()),
               "ApplyEvent: no such event");
  DoApplyEvent(event_index, context);
}

void System::CalcOutputs(const Context& context, std::span<double> y) const {
  EMAPHM_CHECK(y.size() == outputs_.size(), "CalcOutputs: y has the wrong size");
  DoCalcOutputs(context, y.data());
}

int System::DeclareContinuousState(std::string name) {
  state_names_.push_back(std::move(name));
  return static_cast<int>(state_names_.size()) - 1;
}

int System::DeclareDiscreteStates(int count) {
  EMAPHM_CHECK(count >= 0, "negative discrete state count");
  const int first = num_discrete_;
  num_discrete_ += count;
  return first;
}

int System::DeclarePeriodicEvent(std::string name, double period, double offset) {
  EMAPHM_CHECK(period > 0.0, fmt::format("event '{}' needs a positive period", name));
  events_.push_back(PeriodicEvent{std::move(name), period, offset});
  return static_cast<int>(events_.size()) - 1;
}

int System::DeclareOutput(std::string name, std::string unit, std::string description) {
  outputs_.push_back(OutputInfo{std::move(name), std::move(unit), std::move(description)});
  return static_cast<int>(outputs_.size()) - 1;
}

}  // namespace emaphm::sim
