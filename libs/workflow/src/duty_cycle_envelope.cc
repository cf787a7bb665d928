#include "emaphm/workflow/duty_cycle_envelope.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/core/yaml.h"

namespace emaphm::workflow {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxAttempts = 10000;
constexpr const char* kShapeNames[3] = {"sine", "chirp", "trapezoid"};

bool RangeOk(const std::array<double, 2>& r) {
  return std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] <= r[1];
}

std::array<double, 2> ParseRange(const yaml::Node& n) {
  const std::vector<double> v = n.AsDoubleVector();
  if (v.size() != 2 || !(v[0] <= v[1])) throw n.Error("expected [lo, hi] with lo <= hi");
  return {v[0], v[1]};
}

void ReadRange(const yaml::Node& parent, const char* key, std::array<double, 2>* out) {
  if (auto n = parent.Optional(key)) *out = ParseRange(*n);
}

// Points of trapezoidal moves: offset -> offset + A, dwell, -> offset - A, dwell, ... to t_end.
std::string TrapezoidPoints(double offset, double a, double t_move, double t_dwell, double t_end) {
  std::string pts = fmt::format("[0, {:.17g}]", offset);
  double t = 0.5 * t_move;
  double x = offset + a;
  pts += fmt::format(", [{:.17g}, {:.17g}]", t, x);
  while (t < t_end) {
    t += t_dwell;
    pts += fmt::format(", [{:.17g}, {:.17g}]", t, x);
    t += t_move;
    x = x > offset ? offset - a : offset + a;
    pts += fmt::format(", [{:.17g}, {:.17g}]", t, x);
  }
  return pts;
}

}  // namespace

bool DutyCycleEnvelope::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  double total = 0.0;
  for (double w : shape_weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) return fail("shape probabilities must be >= 0");
    total += w;
  }
  if (!(total > 0.0)) return fail("at least one shape needs a probability > 0");
  for (const auto* r : {&amplitude, &frequency, &dwell, &load_low, &load_rise, &load_period,
                        &load_duty, &ambient}) {
    if (!RangeOk(*r)) return fail("every range must be [lo, hi] with lo <= hi");
  }
  if (!(amplitude[0] > 0.0)) return fail("position.amplitude must be > 0");
  if (!(frequency[0] > 0.0)) return fail("position.frequency must be > 0");
  if (!(max_velocity > 0.0)) return fail("position.max_velocity must be > 0");
  if (!(kTwoPi * amplitude[0] * frequency[0] <= max_velocity)) {
    return fail("no amplitude and frequency of the ranges is within max_velocity");
  }
  if (!(dwell[0] >= 0.0 && dwell[1] < 1.0)) return fail("position.dwell must be in [0, 1)");
  if (!(load_period[0] > 0.0)) return fail("load.period must be > 0");
  if (!(load_duty[0] > 0.0 && load_duty[1] < 1.0)) return fail("load.duty must be in (0, 1)");
  if (!(ambient[0] > 0.0)) return fail("ambient_temperature must be > 0 K");
  return true;
}

DutyCycleEnvelope LoadDutyCycleEnvelope(const std::string& path) {
  const yaml::Node root = yaml::Node::LoadFile(path);
  root.CheckKeys(
      {"format", "description", "shapes", "position", "load", "ambient_temperature", "ranges"});
  if (root.Require<std::string>("format") != "emaphm-duty-cycle-envelope") {
    throw root.Child("format").Error("expected 'emaphm-duty-cycle-envelope'");
  }
  DutyCycleEnvelope e;
  e.file = path;
  if (auto s = root.Optional("shapes")) {
    s->CheckKeys({"sine", "chirp", "trapezoid"});
    for (int k = 0; k < 3; ++k) e.shape_weights[k] = s->Get<double>(kShapeNames[k], 0.0);
  }
  if (auto p = root.Optional("position")) {
    p->CheckKeys({"offset", "amplitude", "frequency", "max_velocity", "dwell"});
    e.offset = p->Get<double>("offset", e.offset);
    ReadRange(*p, "amplitude", &e.amplitude);
    ReadRange(*p, "frequency", &e.frequency);
    e.max_velocity = p->Get<double>("max_velocity", e.max_velocity);
    ReadRange(*p, "dwell", &e.dwell);
  }
  if (auto l = root.Optional("load")) {
    l->CheckKeys({"low", "rise", "period", "duty"});
    ReadRange(*l, "low", &e.load_low);
    ReadRange(*l, "rise", &e.load_rise);
    ReadRange(*l, "period", &e.load_period);
    ReadRange(*l, "duty", &e.load_duty);
  }
  ReadRange(root, "ambient_temperature", &e.ambient);
  if (auto r = root.Optional("ranges")) {
    for (const auto& [k, n] : r->Entries()) e.ranges.push_back({k, ParseRange(n)});
  }
  std::string why;
  if (!e.IsValid(&why)) throw root.Error(why);
  return e;
}

std::vector<std::pair<std::string, std::array<double, 2>>> ParseRangeDraws(
    const std::vector<std::string>& specs) {
  std::vector<std::pair<std::string, std::array<double, 2>>> out;
  for (const std::string& s : specs) {
    const auto eq = s.find('=');
    const auto colon = s.find(':', eq == std::string::npos ? 0 : eq);
    const auto bad = [&s] { return InputError(fmt::format("--draw '{}': expected KEY=LO:HI", s)); };
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos) throw bad();
    std::array<double, 2> r{};
    try {
      std::size_t n0 = 0, n1 = 0;
      const std::string lo = s.substr(eq + 1, colon - eq - 1), hi = s.substr(colon + 1);
      r = {std::stod(lo, &n0), std::stod(hi, &n1)};
      if (n0 != lo.size() || n1 != hi.size()) throw bad();
    } catch (const std::exception&) {
      throw bad();
    }
    if (!RangeOk(r)) throw InputError(fmt::format("--draw '{}': expected LO <= HI", s));
    out.push_back({s.substr(0, eq), r});
  }
  return out;
}

DrawnDutyCycle DrawDutyCycle(const DutyCycleEnvelope& e, uint64_t seed, double duration) {
  DrawnDutyCycle out;
  RandomStream shape_rs(seed, "envelope.shape");
  const double total = e.shape_weights[0] + e.shape_weights[1] + e.shape_weights[2];
  const double u = shape_rs.Uniform() * total;
  const int shape = u < e.shape_weights[0]                        ? 0
                    : u < e.shape_weights[0] + e.shape_weights[1] ? 1
                                                                  : 2;

  RandomStream pos(seed, "envelope.position");
  double a = 0.0, f = 0.0, f1 = 0.0, dwell = 0.0, peak = INFINITY;
  for (int attempt = 0; attempt < kMaxAttempts && !(peak <= e.max_velocity); ++attempt) {
    a = pos.Uniform(e.amplitude[0], e.amplitude[1]);
    f = pos.Uniform(e.frequency[0], e.frequency[1]);
    f1 = pos.Uniform(e.frequency[0], e.frequency[1]);
    dwell = pos.Uniform(e.dwell[0], e.dwell[1]);
    if (shape == 0) peak = kTwoPi * f * a;
    if (shape == 1) peak = kTwoPi * std::max(f, f1) * a;
    if (shape == 2) peak = 2.0 * a / ((1.0 - dwell) / (2.0 * f));
  }
  if (!(peak <= e.max_velocity)) {  // IsValid guarantees the smallest sine draw fits
    a = e.amplitude[0];
    f = f1 = e.frequency[0];
  }
  std::string position;
  if (shape == 0) {
    position = fmt::format(
        "{{type: sine, offset: {:.17g}, amplitude: {:.17g}, frequency: {:.17g}}}", e.offset, a, f);
    out.description = fmt::format("sine {:.1f} mm {:.3f} Hz", 1e3 * a, f);
  } else if (shape == 1) {
    position = fmt::format(
        "{{type: chirp, offset: {:.17g}, amplitude: {:.17g}, f0: {:.17g}, f1: {:.17g}, "
        "sweep_time: {:.17g}}}",
        e.offset, a, f, f1, duration);
    out.description = fmt::format("chirp {:.1f} mm {:.3f}-{:.3f} Hz", 1e3 * a, f, f1);
  } else {
    const double half = 0.5 / f;
    position =
        fmt::format("{{type: table, points: [{}]}}",
                    TrapezoidPoints(e.offset, a, (1.0 - dwell) * half, dwell * half, duration));
    out.description = fmt::format("trapezoid {:.1f} mm {:.3f} Hz dwell {:.2f}", 1e3 * a, f, dwell);
  }
  out.overrides.push_back("profiles.position=" + position);

  RandomStream load(seed, "envelope.load");
  const double low = load.Uniform(e.load_low[0], e.load_low[1]);
  const double high = low + load.Uniform(e.load_rise[0], e.load_rise[1]);
  const double period = load.Uniform(e.load_period[0], e.load_period[1]);
  const double duty = load.Uniform(e.load_duty[0], e.load_duty[1]);
  out.overrides.push_back(fmt::format(
      "profiles.load={{type: rectangular, low: {:.17g}, high: {:.17g}, period: {:.17g}, "
      "duty: {:.17g}}}",
      low, high, period, duty));
  RandomStream amb(seed, "envelope.ambient");
  const double t_amb = amb.Uniform(e.ambient[0], e.ambient[1]);
  out.overrides.push_back(fmt::format("bed.ambient_temperature={:.17g}", t_amb));
  out.description += fmt::format(", load {:.2f}/{:.2f} kN {:.2f} s duty {:.2f}, ambient {:.1f} K",
                                 1e-3 * low, 1e-3 * high, period, duty, t_amb);
  for (const auto& [key, r] : e.ranges) {
    RandomStream rs(seed, "envelope.range." + key);
    const double v = rs.Uniform(r[0], r[1]);
    out.overrides.push_back(fmt::format("{}={:.17g}", key, v));
    out.description += fmt::format(", {} {:.4g}", key, v);
  }
  return out;
}

}  // namespace emaphm::workflow
