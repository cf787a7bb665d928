#include "emaphm/diagnosis/reduced_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/core/error.h"
#include "emaphm/core/units.h"

namespace emaphm::diagnosis {

std::vector<std::pair<std::string, std::string>> SignalNames::Required() const {
  return {{ram_position, "m"},     {motor_angle, "rad"},       {phase_current[0], "A"},
          {phase_current[1], "A"}, {phase_current[2], "A"},    {bus_voltage, "V"},
          {bus_current, "A"},      {winding_temperature, "K"}, {load_force, "N"},
          {current_command, "A"}};
}

double ReducedModelParams::Scale() const {
  if (position_scale != 0.0) return position_scale;
  return lead / (2.0 * units::kPi * gear_ratio);
}

bool ReducedModelParams::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(lead > 0.0)) return fail("lead must be > 0");
  if (!(gear_ratio > 0.0)) return fail("gear_ratio must be > 0");
  if (!(current_limit > 0.0)) return fail("current_limit must be > 0");
  if (!(torque_constant > 0.0)) return fail("torque_constant must be > 0");
  if (!(resistance_ref > 0.0)) return fail("resistance_ref must be > 0");
  if (!(coulomb >= 0.0)) return fail("coulomb must be >= 0");
  if (!(viscous >= 0.0)) return fail("viscous must be >= 0");
  if (!(inertia >= 0.0)) return fail("inertia must be >= 0");
  if (!(efficiency_drive > 0.0 && efficiency_drive <= 1.0))
    return fail("efficiency_drive must be in (0, 1]");
  if (!(efficiency_back >= 0.0 && efficiency_back <= 1.0))
    return fail("efficiency_back must be in [0, 1]");
  if (!(friction_smoothing_speed > 0.0)) return fail("friction_smoothing_speed must be > 0");
  return true;
}

namespace {

// Values of `name` converted to SI, with dimension check against `si_unit`.
std::vector<double> ChannelSi(const TimeSeries& ts, const std::string& name,
                              const std::string& si_unit, const std::string& source) {
  const Channel* c = ts.Find(name);
  if (c == nullptr) {
    throw InputError(SourceMark{source, 0, 0}, name,
                     "missing channel (the diagnosis needs it; map it in the config's "
                     "'channel_map' section)");
  }
  const std::string unit = c->unit.empty() ? std::string("1") : c->unit;
  const auto info = LookupUnit(unit);
  const auto want = LookupUnit(si_unit);
  EMAPHM_CHECK(want.has_value(), "unknown SI unit " + si_unit);
  if (!info || !(info->dimension == want->dimension)) {
    throw InputError(SourceMark{source, 0, 0}, name,
                     fmt::format("channel has unit '{}' but the diagnosis needs a unit of the "
                                 "same dimension as '{}'",
                                 c->unit, si_unit));
  }
  if (c->values.size() != ts.size()) {
    throw InputError(
        SourceMark{source, 0, 0}, name,
        fmt::format("channel has {} samples but time has {}", c->values.size(), ts.size()));
  }
  std::vector<double> v(c->values.size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = info->scale * c->values[k] + info->offset;
  return v;
}

}  // namespace

SampleData ExtractSamples(const TimeSeries& ts, const SignalNames& names,
                          const ExtractOptions& options, std::size_t* nan_skipped) {
  const std::string& src = options.source_name;
  const std::size_t n = ts.size();
  if (n < 2) throw InputError(SourceMark{src, 0, 0}, "time", "fewer than 2 samples");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(ts.time()[k])) {
      throw InputError(SourceMark{src, 0, 0}, "time",
                       fmt::format("time is not finite at row {}", k));
    }
    if (k > 0 && !(ts.time()[k] > ts.time()[k - 1])) {
      throw InputError(SourceMark{src, 0, 0}, "time",
                       fmt::format("time is not strictly increasing at row {} (t = {} after {})", k,
                                   ts.time()[k], ts.time()[k - 1]));
    }
  }
  std::vector<std::string> missing;
  for (const auto& [name, unit] : names.Required()) {
    if (ts.Find(name) == nullptr) missing.push_back(name);
  }
  if (missing.size() > 1) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError(SourceMark{src, 0, 0}, missing.front(),
                     fmt::format("{} channels the diagnosis needs are missing: {} (map them in "
                                 "the config's 'channel_map' section)",
                                 missing.size(), list));
  }
  std::vector<std::vector<double>> cols;
  std::vector<std::string> col_names;
  for (const auto& [name, unit] : names.Required()) {
    cols.push_back(ChannelSi(ts, name, unit, src));
    col_names.push_back(name);
  }
  std::vector<double> limited;
  if (!names.current_limited.empty() && ts.Find(names.current_limited) != nullptr) {
    limited = ChannelSi(ts, names.current_limited, "1", src);
  } else {
    limited.assign(n, 0.0);
  }
  SampleData d;
  std::size_t skipped = 0;
  for (std::size_t k = 0; k < n; ++k) {
    bool bad = false;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (!std::isfinite(cols[c][k])) {
        if (!options.skip_nan) {
          throw InputError(SourceMark{src, 0, 0}, col_names[c],
                           fmt::format("sample at row {} (t = {} s) is not a finite number; set "
                                       "'input.skip_nan: true' to skip such rows",
                                       k, ts.time()[k]));
        }
        bad = true;
      }
    }
    if (bad) {
      ++skipped;
      continue;
    }
    const double ia = cols[2][k], ib = cols[3][k], ic = cols[4][k];
    const double sum_i2 = ia * ia + ib * ib + ic * ic;
    double i_eq = 0.0;
    if (options.current_method == CurrentMethod::kAngle) {
      const double th = options.pole_pairs * cols[1][k] + options.angle_offset;
      const double c = options.back_emf == BackEmfShape::kSinusoidal ? 1.5 : 2.0;
      i_eq = (BackEmfShapeValue(options.back_emf, th) * ia +
              BackEmfShapeValue(options.back_emf, th - kPhaseShift) * ib +
              BackEmfShapeValue(options.back_emf, th - 2.0 * kPhaseShift) * ic) /
             c;
    } else {
      // Current-vector magnitude sqrt(sum i_k^2 / 2) (not biased by the rectified noise of a
      // non-conducting phase, unlike sum |i_k| / 2) with the sign of the current demand.
      i_eq = (cols[9][k] < 0.0 ? -1.0 : 1.0) * std::sqrt(0.5 * sum_i2);
    }
    d.t.push_back(ts.time()[k]);
    d.x_meas.push_back(cols[0][k]);
    d.theta.push_back(cols[1][k]);
    d.i_eq.push_back(i_eq);
    d.sum_i2.push_back(sum_i2);
    d.power.push_back(cols[5][k] * cols[6][k]);
    d.temperature.push_back(cols[7][k]);
    d.force.push_back(cols[8][k]);
    d.limited.push_back(std::isfinite(limited[k]) && limited[k] > 0.5 ? 1 : 0);
    for (int p = 0; p < 3; ++p) d.phase_current[p].push_back(cols[2 + p][k]);
  }
  if (nan_skipped != nullptr) *nan_skipped = skipped;
  if (d.size() < 2) throw InputError(SourceMark{src, 0, 0}, "time", "fewer than 2 valid samples");
  return d;
}

double RunStartPositionOffset(const SampleData& data, const ReducedModelParams& model,
                              double duration) {
  if (data.size() == 0) return model.position_offset;
  const double s = model.Scale(), t_end = data.t.front() + duration;
  const bool has_force = data.force.size() == data.size();  // no load cell: rigid
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < data.size() && (n == 0 || data.t[k] <= t_end); ++k, ++n) {
    sum +=
        data.x_meas[k] - s * data.theta[k] + (has_force ? model.compliance * data.force[k] : 0.0);
  }
  return sum / static_cast<double>(n);
}

ReducedModelParams ReferencedModel(const SampleData& data, const ReducedModelParams& model,
                                   const ExtractOptions& options) {
  ReducedModelParams m = model;
  if (options.position_reference == PositionReference::kRunStart) {
    m.position_offset = RunStartPositionOffset(data, model, options.position_reference_time);
  }
  return m;
}

std::vector<Bin> MakeBins(const SampleData& data, std::size_t begin, std::size_t end,
                          std::size_t bin_samples, std::size_t guard_samples,
                          std::size_t residual_guard_samples) {
  std::vector<Bin> bins;
  end = std::min(end, data.size());
  if (bin_samples < 1 || end <= begin + 1) return bins;
  bins.reserve((end - begin) / bin_samples + 1);
  for (std::size_t s0 = begin; s0 + bin_samples <= end; s0 += bin_samples) {
    const std::size_t s1 = s0 + bin_samples;  // exclusive
    Bin b;
    const double inv = 1.0 / static_cast<double>(bin_samples);
    for (std::size_t k = s0; k < s1; ++k) {
      b.i_eq += data.i_eq[k];
      b.sum_i2 += data.sum_i2[k];
      b.power += data.power[k];
      b.temperature += data.temperature[k];
      b.force += data.force[k];
      b.theta += data.theta[k];
      b.x_meas += data.x_meas[k];
    }
    b.i_eq *= inv;
    b.sum_i2 *= inv;
    b.power *= inv;
    b.temperature *= inv;
    b.force *= inv;
    b.theta *= inv;
    b.x_meas *= inv;
    // Mean speed over the bin from the angle at its ends (one sample beyond, where available).
    const std::size_t a = s0;
    const std::size_t z = std::min(s1, data.size() - 1);
    b.w = (data.theta[z] - data.theta[a]) / (data.t[z] - data.t[a]);
    b.t = 0.5 * (data.t[s0] + data.t[s1 - 1]);
    // A limited sample within guard_samples of the bin invalidates it; one only within
    // residual_guard_samples leaves it valid but near the limit.
    const std::size_t reach = std::max(guard_samples, residual_guard_samples);
    const std::size_t g0 = s0 >= reach ? s0 - reach : 0;
    const std::size_t g1 = std::min(data.size(), s1 + reach);
    for (std::size_t k = g0; k < g1; ++k) {
      if (data.limited[k] == 0) continue;
      if (k + guard_samples >= s0 && k < s1 + guard_samples) {
        b.electrical_valid = false;
        b.near_limit = false;
        break;
      }
      b.near_limit = true;
    }
    bins.push_back(b);
  }
  // Bin-mean acceleration (w(end) - w(start)) / T from the speeds at the bin edges, each a
  // central angle difference over +-2 samples: matches the bin mean of J dw/dt in the torque
  // balance even when the speed ripples within the bin.
  auto edge_speed = [&](std::size_t s) {
    const std::size_t h = 2;
    const std::size_t lo = s >= begin + h ? s - h : begin;
    const std::size_t hi = std::min(s + h, end - 1);
    return (data.theta[hi] - data.theta[lo]) / (data.t[hi] - data.t[lo]);
  };
  for (std::size_t j = 0; j < bins.size(); ++j) {
    const std::size_t s0 = begin + j * bin_samples;
    const std::size_t s1 = std::min(s0 + bin_samples, end - 1);
    bins[j].dw = (edge_speed(s1) - edge_speed(s0)) / (data.t[s1] - data.t[s0]);
  }
  return bins;
}

double RippleAliasDistance(double w, int pole_pairs, int harmonic, double sample_rate) {
  const double f = static_cast<double>(harmonic * pole_pairs) * std::abs(w) / kTwoPi;
  const double m = std::round(f / sample_rate);
  if (m < 1.0) return std::numeric_limits<double>::infinity();
  return std::abs(f - m * sample_rate);
}

std::size_t MarkRippleAliasedBins(std::vector<Bin>* bins, double sample_rate, int pole_pairs,
                                  double bin_seconds, double window_seconds, int harmonics) {
  if (harmonics < 1) return 0;
  const double bias_band = 20.0 / (kTwoPi * 0.5 * window_seconds);
  const double pass_band = 0.5 / bin_seconds;
  std::size_t marked = 0;
  for (Bin& b : *bins) {
    b.ripple_passband = RippleAliasDistance(b.w, pole_pairs, 6, sample_rate) < pass_band;
    for (int k = 1; k <= harmonics; ++k) {
      if (RippleAliasDistance(b.w, pole_pairs, 6 * k, sample_rate) < bias_band) {
        b.ripple_aliased = true;
        b.electrical_valid = false;
        ++marked;
        break;
      }
    }
  }
  return marked;
}

double ReflectedLoadTorque(const ReducedModelParams& p, double force, double w) {
  return ReflectedLoadTorque(p, force, w, p.efficiency_drive);
}

double ReflectedLoadTorque(const ReducedModelParams& p, double force, double w,
                           double efficiency_drive) {
  const double tau = p.Scale() * force;  // virtual work: tau d(theta) = F dx
  return tau * w > 0.0 ? tau / efficiency_drive : tau * p.efficiency_back;
}

ModelState NominalState(const ReducedModelParams& p) {
  ModelState s;
  s.kappa = 1.0;
  s.coulomb = p.coulomb;
  s.viscous = p.viscous;
  s.resistance_ref = p.resistance_ref;
  s.gain = 1.0;
  s.bias = 0.0;
  s.inertia = p.inertia;
  s.efficiency_drive = p.efficiency_drive;
  return s;
}

double TorqueResidual(const ReducedModelParams& p, const ModelState& s, const Bin& b) {
  return s.kappa * p.torque_constant * b.i_eq -
         (s.coulomb * SmoothSign(b.w / p.friction_smoothing_speed) + s.viscous * b.w +
          s.inertia * b.dw + ReflectedLoadTorque(p, b.force, b.w, s.efficiency_drive));
}

double PowerResidual(const ReducedModelParams& p, const ModelState& s, const Bin& b) {
  const double r = s.resistance_ref * (1.0 + p.temp_coefficient * (b.temperature - p.temp_ref));
  return b.power -
         (s.kappa * (r * b.sum_i2 + p.torque_constant * b.i_eq * b.w) + p.bus_power_offset);
}

double PositionResidual(const ReducedModelParams& p, const ModelState& s, const Bin& b) {
  return b.x_meas - (s.gain * p.EncoderPosition(b.theta, b.force) + s.bias);
}

}  // namespace emaphm::diagnosis
