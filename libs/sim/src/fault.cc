#include "emaphm/sim/fault.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace emaphm::sim {

double FaultEnvelope::At(double t) const {
  switch (shape) {
    case Shape::kStep:
      return (t >= start && t < end) ? 1.0 : 0.0;
    case Shape::kRamp:
      if (t < start || t >= end) return 0.0;
      if (t >= full) return 1.0;
      return (t - start) / (full - start);
    case Shape::kIntermittent: {
      if (t < start || t >= end) return 0.0;
      const double phase = (t - start) / period;
      return (phase - std::floor(phase)) < duty ? 1.0 : 0.0;
    }
    case Shape::kProgressive:
      if (t < start || t >= end) return 0.0;
      if (t >= full) return 1.0;
      return std::pow((t - start) / (full - start), exponent);
    case Shape::kPiecewise: {
      if (times.empty()) return 0.0;
      if (t <= times.front()) return levels.front();
      if (t >= times.back()) return levels.back();
      const auto it = std::upper_bound(times.begin(), times.end(), t);
      const auto i = static_cast<std::size_t>(it - times.begin());
      const double dt = times[i] - times[i - 1];
      if (dt <= 0.0) return levels[i];
      return levels[i - 1] + (levels[i] - levels[i - 1]) * (t - times[i - 1]) / dt;
    }
  }
  return 0.0;
}

std::string FaultEnvelope::Describe() const {
  switch (shape) {
    case Shape::kStep:
      return fmt::format("step on [{:g}, {:g}) s", start, end);
    case Shape::kRamp:
      return fmt::format("ramp from {:g} s to full at {:g} s, off at {:g} s", start, full, end);
    case Shape::kIntermittent:
      return fmt::format("intermittent on [{:g}, {:g}) s, period {:g} s, duty {:g}", start, end,
                         period, duty);
    case Shape::kProgressive:
      return fmt::format("progressive from {:g} s to full at {:g} s (exponent {:g}), off at {:g} s",
                         start, full, exponent, end);
    case Shape::kPiecewise:
      return fmt::format("piecewise through {} points", times.size());
  }
  return "";
}

const char* FaultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kGain:
      return "gain";
    case FaultKind::kBias:
      return "bias";
    case FaultKind::kNoise:
      return "noise";
    case FaultKind::kStuck:
      return "stuck";
    case FaultKind::kDrift:
      return "drift";
    case FaultKind::kOffset:
      return "offset";
  }
  return "?";
}

double Fault::Truth(double t) const {
  const double a = envelope.At(t);
  switch (kind) {
    case FaultKind::kGain:
      return 1.0 + a * (value - 1.0);
    case FaultKind::kBias:
    case FaultKind::kNoise:
    case FaultKind::kOffset:
      return a * value;
    case FaultKind::kStuck:
      return a >= 0.5 ? 1.0 : 0.0;
    case FaultKind::kDrift:
      return a * value * std::max(0.0, t - envelope.start);
  }
  return 0.0;
}

FaultKind ParseFaultKind(const yaml::Node& node) {
  const auto s = node.As<std::string>();
  if (s == "gain") return FaultKind::kGain;
  if (s == "bias") return FaultKind::kBias;
  if (s == "noise") return FaultKind::kNoise;
  if (s == "stuck") return FaultKind::kStuck;
  if (s == "drift") return FaultKind::kDrift;
  if (s == "offset") return FaultKind::kOffset;
  throw node.Error(fmt::format(
      "unknown fault kind '{}' (expected gain, bias, noise, stuck, drift or offset)", s));
}

FaultEnvelope ParseFaultEnvelope(const yaml::Node& node) {
  node.ExpectMap();
  FaultEnvelope e;
  const auto shape_node = node.Child("shape");
  const auto shape = shape_node.As<std::string>();
  auto time_or = [&](const char* key, double def) {
    return node.Has(key) ? node.Require<double>(key) : def;
  };
  const double inf = std::numeric_limits<double>::infinity();
  if (shape == "step") {
    node.CheckKeys({"shape", "start", "end"});
    e.shape = FaultEnvelope::Shape::kStep;
  } else if (shape == "ramp") {
    node.CheckKeys({"shape", "start", "full", "end"});
    e.shape = FaultEnvelope::Shape::kRamp;
    e.full = node.Require<double>("full");
  } else if (shape == "intermittent") {
    node.CheckKeys({"shape", "start", "end", "period", "duty"});
    e.shape = FaultEnvelope::Shape::kIntermittent;
    e.period = node.RequirePositive("period");
    e.duty = node.Has("duty") ? node.RequireInRange("duty", 0.0, 1.0) : 0.5;
  } else if (shape == "progressive") {
    node.CheckKeys({"shape", "start", "full", "end", "exponent"});
    e.shape = FaultEnvelope::Shape::kProgressive;
    e.full = node.Require<double>("full");
    e.exponent = node.Has("exponent") ? node.RequirePositive("exponent") : 2.0;
  } else if (shape == "piecewise") {
    node.CheckKeys({"shape", "points"});
    e.shape = FaultEnvelope::Shape::kPiecewise;
    const auto pts = node.Child("points");
    for (const auto& item : pts.Items()) {
      const auto v = item.AsDoubleVector();
      if (v.size() != 2) throw item.Error("expected a [time, level] pair");
      if (!e.times.empty() && v[0] < e.times.back()) throw item.Error("time must be non-decreasing");
      if (!(v[1] >= 0.0 && v[1] <= 1.0)) throw item.Error("level must be in [0, 1]");
      e.times.push_back(v[0]);
      e.levels.push_back(v[1]);
    }
    if (e.times.empty()) throw pts.Error("a piecewise envelope needs at least one point");
    e.start = e.times.front();
    return e;
  } else {
    throw shape_node.Error(fmt::format(
        "unknown fault profile '{}' (expected step, ramp, intermittent, progressive or piecewise)",
        shape));
  }
  e.start = time_or("start", 0.0);
  e.end = time_or("end", inf);
  if (!(e.end > e.start)) throw node.Child("end").Error("end must be after start");
  if (e.shape == FaultEnvelope::Shape::kRamp || e.shape == FaultEnvelope::Shape::kProgressive) {
    if (!(e.full > e.start)) throw node.Child("full").Error("full must be after start");
  }
  return e;
}

void SignalFaults::Add(int slot, Fault fault) {
  by_slot_[static_cast<std::size_t>(slot)].push_back(static_cast<int>(faults_.size()));
  faults_.push_back(std::move(fault));
}

SignalFaults::State SignalFaults::MakeState(uint64_t seed) const {
  State s;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    s.noise.emplace_back(seed, fmt::format("fault.{}.noise.{}", faults_[i].target, i));
  }
  s.held.assign(faults_.size(), 0.0);
  s.holding.assign(faults_.size(), 0);
  return s;
}

double SignalFaults::Apply(int slot, double t, double y, State& state) const {
  for (int fi : by_slot_[static_cast<std::size_t>(slot)]) {
    const auto i = static_cast<std::size_t>(fi);
    const Fault& f = faults_[i];
    const double a = f.envelope.At(t);
    switch (f.kind) {
      case FaultKind::kGain:
        y *= 1.0 + a * (f.value - 1.0);
        break;
      case FaultKind::kBias:
      case FaultKind::kOffset:
        y += a * f.value;
        break;
      case FaultKind::kNoise:
        if (a > 0.0) y += a * f.value * state.noise[i].Normal();
        break;
      case FaultKind::kStuck:
        if (a >= 0.5) {
          if (!state.holding[i]) {
            state.holding[i] = 1;
            state.held[i] = f.has_value ? f.value : y;
          }
          y = state.held[i];
        } else {
          state.holding[i] = 0;
        }
        break;
      case FaultKind::kDrift:
        y += a * f.value * std::max(0.0, t - f.envelope.start);
        break;
    }
  }
  return y;
}

}  // namespace emaphm::sim
