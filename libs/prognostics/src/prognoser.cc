#include "emaphm/prognostics/prognoser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/core/error.h"
#include "emaphm/core/numbers.h"

namespace emaphm::prognostics {

namespace dg = emaphm::degradation;

namespace {

// Normalised weights into data->weight; returns the effective sample size 1 / sum w^2.
double Normalize(PrognoserData* d) {
  const std::size_t n = d->log_weight.size();
  double top = -kInf;
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, d->log_weight[i]);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    d->weight[i] = std::exp(d->log_weight[i] - top);
    sum += d->weight[i];
  }
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    d->weight[i] /= sum;
    sum2 += d->weight[i] * d->weight[i];
  }
  return 1.0 / sum2;
}

// Systematic resampling: `count` indices into d->index from the normalised weights, with
// positions (u + j) / count, u ~ U[0, 1).
void SystematicIndices(const std::vector<double>& weight, int count, RandomStream* rng,
                       std::vector<int>* index) {
  const double u = rng->Uniform();
  double cumulative = weight[0];
  int i = 0;
  const int last = static_cast<int>(weight.size()) - 1;
  for (int j = 0; j < count; ++j) {
    const double position = (u + j) / count;
    while (position > cumulative && i < last) cumulative += weight[++i];
    (*index)[j] = i;
  }
}

void Gather(std::vector<double>* v, std::vector<double>* scratch, const std::vector<int>& index,
            int n) {
  for (int j = 0; j < n; ++j) (*scratch)[j] = (*v)[index[j]];
  v->swap(*scratch);
}

constexpr int kMaxDim = dg::kMaxStates + dg::kMaxRateParameters;

// Which state components of particle i are positive (bit k for x_k): the kernel works on their
// logarithms, so particles are grouped by this mask.
int PositiveMask(const PrognoserData& d, int i) {
  return (d.x0[i] > 0.0 ? 1 : 0) | (d.x1[i] > 0.0 ? 2 : 0);
}

// z = (ln x_k for the mask's components, ln m_k); returns the dimension.
int ToLog(const PrognoserData& d, int i, int mask, int np, double z[kMaxDim]) {
  int n = 0;
  if (mask & 1) z[n++] = std::log(d.x0[i]);
  if (mask & 2) z[n++] = std::log(d.x1[i]);
  z[n++] = std::log(d.m0[i]);
  if (np > 1) z[n++] = std::log(d.m1[i]);
  return n;
}

void FromLog(PrognoserData* d, int i, int mask, int np, const double z[kMaxDim]) {
  int n = 0;
  if (mask & 1) d->x0[i] = std::exp(z[n++]);
  if (mask & 2) d->x1[i] = std::exp(z[n++]);
  d->m0[i] = std::exp(z[n++]);
  if (np > 1) d->m1[i] = std::exp(z[n++]);
}

// Lower Cholesky factor of a positive semi-definite matrix (a pivot that vanishes gives a zero
// column: no jitter along that direction).
void CholeskySemidefinite(const double c[kMaxDim][kMaxDim], int n, double l[kMaxDim][kMaxDim]) {
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) l[i][j] = 0.0;
    double pivot = c[j][j];
    for (int k = 0; k < j; ++k) pivot -= l[j][k] * l[j][k];
    if (!(pivot > 1e-14 * c[j][j]) || !(pivot > 0.0)) continue;
    l[j][j] = std::sqrt(pivot);
    for (int i = j + 1; i < n; ++i) {
      double v = c[i][j];
      for (int k = 0; k < j; ++k) v -= l[i][k] * l[j][k];
      l[i][j] = v / l[j][j];
    }
  }
}

// The Liu-West kernel on the resampled (equally weighted) particles of one mask group:
// z <- a z + (1 - a) mean + sqrt(1 - a^2) L eps, L L^T the group's covariance of z.
void KernelGroup(const PrognoserModel& model, PrognoserData* d, int mask, double a) {
  const int n = model.options.particles;
  const int np = dg::NumRateParameters(model.progression);
  double z[kMaxDim], mean[kMaxDim] = {}, cov[kMaxDim][kMaxDim] = {}, l[kMaxDim][kMaxDim];
  int dim = 0, members = 0;
  for (int i = 0; i < n; ++i) {
    if (PositiveMask(*d, i) != mask) continue;
    dim = ToLog(*d, i, mask, np, z);
    ++members;
    for (int r = 0; r < dim; ++r) {
      mean[r] += z[r];
      for (int c = 0; c <= r; ++c) cov[r][c] += z[r] * z[c];
    }
  }
  if (members < 2) return;
  for (int r = 0; r < dim; ++r) mean[r] /= members;
  for (int r = 0; r < dim; ++r) {
    for (int c = 0; c <= r; ++c) {
      cov[r][c] = std::max(r == c ? 0.0 : -kInf, cov[r][c] / members - mean[r] * mean[c]);
      cov[c][r] = cov[r][c];
    }
  }
  CholeskySemidefinite(cov, dim, l);
  const double h = std::sqrt(1.0 - a * a);
  for (int i = 0; i < n; ++i) {
    if (PositiveMask(*d, i) != mask) continue;
    ToLog(*d, i, mask, np, z);
    double eps[kMaxDim];
    for (int r = 0; r < dim; ++r) eps[r] = d->filter_rng.Normal();
    for (int r = 0; r < dim; ++r) {
      double jitter = 0.0;
      for (int c = 0; c <= r; ++c) jitter += l[r][c] * eps[c];
      z[r] = a * z[r] + (1.0 - a) * mean[r] + h * jitter;
    }
    FromLog(d, i, mask, np, z);
  }
}

// Systematic resampling, then the Liu-West kernel per group of particles with the same positive
// state components.
void Resample(const PrognoserModel& model, PrognoserData* d) {
  const int n = model.options.particles;
  SystematicIndices(d->weight, n, &d->filter_rng, &d->index);
  Gather(&d->x0, &d->scratch[0], d->index, n);
  Gather(&d->x1, &d->scratch[1], d->index, n);
  Gather(&d->m0, &d->scratch[2], d->index, n);
  Gather(&d->m1, &d->scratch[3], d->index, n);
  std::fill(d->log_weight.begin(), d->log_weight.end(), 0.0);
  std::fill(d->weight.begin(), d->weight.end(), 1.0 / n);
  ++d->resamplings;
  const double delta = model.options.parameter_discount;
  if (delta >= 1.0) return;
  const double a = (3.0 * delta - 1.0) / (2.0 * delta);
  for (int mask = 0; mask < 4; ++mask) KernelGroup(model, d, mask, a);
}

double ParticleSeverity(const PrognoserModel& model, const PrognoserData& d, int i) {
  dg::ProgressionState s;
  s.x = {d.x0[i], d.x1[i]};
  return dg::Severity(model.progression, s);
}

}  // namespace

bool PrognoserOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (particles < 2 || particles > 10000000) return fail("particles must be in [2, 1e7]");
  if (prediction_samples < 1 || prediction_samples > 10000000) {
    return fail("prediction_samples must be in [1, 1e7]");
  }
  if (!(end_of_life_severity > 0.0) || !std::isfinite(end_of_life_severity)) {
    return fail("end_of_life_severity must be > 0");
  }
  if (!(resample_threshold >= 0.0 && resample_threshold <= 1.0)) {
    return fail("resample_threshold must be in [0, 1]");
  }
  if (!(parameter_discount > 1.0 / 3.0 && parameter_discount <= 1.0)) {
    return fail("parameter_discount must be in (1/3, 1]");
  }
  if (!(horizon >= 0.0)) return fail("horizon must be >= 0 s (0 = unbounded)");
  if (prediction_steps < 1 || prediction_steps > 100000) {
    return fail("prediction_steps must be in [1, 100000]");
  }
  if (!(sigma_scale > 0.0) || !std::isfinite(sigma_scale)) return fail("sigma_scale must be > 0");
  if (!(min_sigma >= 0.0) || !std::isfinite(min_sigma)) return fail("min_sigma must be >= 0");
  if (!(initial.severity >= 0.0 && initial.severity_sigma >= 0.0 && initial.consumed_life >= 0.0 &&
        initial.consumed_life_sigma >= 0.0)) {
    return fail("initial severity, consumed life and their sigmas must be >= 0");
  }
  if (error != nullptr) error->clear();
  return true;
}

PrognoserModel MakePrognoserModel(const dg::ProgressionModel& progression,
                                  const dg::Usage& expected_usage,
                                  const PrognoserOptions& options) {
  std::string err;
  if (!progression.IsValid(&err)) throw InputError(fmt::format("progression: {}", err));
  if (!expected_usage.IsValid(&err)) throw InputError(fmt::format("usage: {}", err));
  if (!options.IsValid(&err)) throw InputError(fmt::format("prognoser: {}", err));
  PrognoserModel model{progression, dg::MeanStress(progression, expected_usage), 0.0, 0.0, options};
  model.stress_mean = dg::DrivingStress(progression, model.expected_stress);
  model.stress_variance_rate =
      expected_usage.mission_duration * dg::DrivingStressVariance(progression, expected_usage);
  return model;
}

PrognoserData::PrognoserData(const PrognoserModel& model)
    : x0(model.options.particles),
      x1(model.options.particles),
      m0(model.options.particles, 1.0),
      m1(model.options.particles, 1.0),
      log_weight(model.options.particles),
      weight(model.options.particles),
      index(std::max(model.options.particles, model.options.prediction_samples)),
      rul(model.options.prediction_samples),
      filter_rng(model.options.seed, "prognoser.filter"),
      predict_rng(model.options.seed, "prognoser.predict") {
  for (auto& s : scratch) s.resize(model.options.particles);
}

void Initialize(const PrognoserModel& model, PrognoserData* d, double t0) {
  const PrognoserOptions& o = model.options;
  d->filter_rng = RandomStream(o.seed, "prognoser.filter");
  d->predict_rng = RandomStream(o.seed, "prognoser.predict");
  d->time = t0;
  d->updates = d->skipped = d->resamplings = 0;
  const int np = dg::NumRateParameters(model.progression);
  const double sigma0 = dg::RateScatter(model.progression, 0);
  const double sigma1 = np > 1 ? dg::RateScatter(model.progression, 1) : 0.0;
  for (int i = 0; i < o.particles; ++i) {
    const double severity =
        std::max(0.0, o.initial.severity + o.initial.severity_sigma * d->filter_rng.Normal());
    const double life = std::max(
        0.0, o.initial.consumed_life + o.initial.consumed_life_sigma * d->filter_rng.Normal());
    const dg::ProgressionState s = dg::StateFromSeverity(model.progression, severity, life);
    d->x0[i] = s.x[0];
    d->x1[i] = s.x[1];
    d->m0[i] = std::exp(sigma0 * d->filter_rng.Normal());
    d->m1[i] = np > 1 ? std::exp(sigma1 * d->filter_rng.Normal()) : 1.0;
    d->log_weight[i] = 0.0;
    d->weight[i] = 1.0 / o.particles;
  }
}

void Propagate(const PrognoserModel& model, PrognoserData* d, double t, const dg::Stress& stress) {
  const double dt = t - d->time;
  EMAPHM_CHECK(dt >= 0.0, "prognoser: time must not decrease");
  if (dt == 0.0) return;
  const int n = model.options.particles;
  const double vol = dg::RateVolatility(model.progression) * std::sqrt(dt);
  const bool two = dg::NumRateParameters(model.progression) > 1;
  for (int i = 0; i < n; ++i) {
    dg::ProgressionState s;
    s.x = {d->x0[i], d->x1[i]};
    const double scales[2] = {d->m0[i], d->m1[i]};
    dg::Advance(model.progression, stress, dt, scales, &s);
    d->x0[i] = s.x[0];
    d->x1[i] = s.x[1];
    if (vol > 0.0) {
      d->m0[i] *= std::exp(vol * d->filter_rng.Normal());
      if (two) d->m1[i] *= std::exp(vol * d->filter_rng.Normal());
    }
  }
  d->time = t;
}

void Update(const PrognoserModel& model, PrognoserData* d, double t, double y, double sigma,
            const dg::Stress& stress) {
  Propagate(model, d, t, stress);
  const double s = std::max(model.options.min_sigma, model.options.sigma_scale * sigma);
  if (!std::isfinite(y) || !std::isfinite(s) || !(s > 0.0)) {
    ++d->skipped;
    return;
  }
  const double inv = 1.0 / s;
  for (int i = 0; i < model.options.particles; ++i) {
    const double r = (y - ParticleSeverity(model, *d, i)) * inv;
    d->log_weight[i] -= 0.5 * r * r;
  }
  ++d->updates;
  const double ess = Normalize(d);
  if (ess < model.options.resample_threshold * model.options.particles) Resample(model, d);
}

void Update(const PrognoserModel& model, PrognoserData* d, double t, double y, double sigma) {
  Update(model, d, t, y, sigma, model.expected_stress);
}

FilterEstimate Estimate(const PrognoserModel& model, const PrognoserData& data) {
  FilterEstimate e;
  const int n = model.options.particles;
  double top = -kInf;
  for (double lw : data.log_weight) top = std::max(top, lw);
  double sum = 0.0, sum2 = 0.0, s1 = 0.0, s2 = 0.0;
  double l1[2] = {0, 0}, l2[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    const double w = std::exp(data.log_weight[i] - top);
    const double h = ParticleSeverity(model, data, i);
    const double l[2] = {std::log(data.m0[i]), std::log(data.m1[i])};
    sum += w;
    sum2 += w * w;
    s1 += w * h;
    s2 += w * h * h;
    for (int k = 0; k < 2; ++k) {
      l1[k] += w * l[k];
      l2[k] += w * l[k] * l[k];
    }
  }
  e.severity_mean = s1 / sum;
  e.severity_sd = std::sqrt(std::max(0.0, s2 / sum - e.severity_mean * e.severity_mean));
  for (int k = 0; k < dg::NumRateParameters(model.progression); ++k) {
    e.log_rate_mean[k] = l1[k] / sum;
    e.log_rate_sd[k] =
        std::sqrt(std::max(0.0, l2[k] / sum - e.log_rate_mean[k] * e.log_rate_mean[k]));
  }
  e.effective_sample_size = sum * sum / sum2;
  return e;
}

namespace {

// Time for the cumulative stress to grow by q under the future use (inverse Gaussian first
// passage, or q / mu when the use is deterministic).
double PassageTime(const PrognoserModel& model, double q, RandomStream* rng) {
  const double mean = q / model.stress_mean;
  if (model.stress_variance_rate <= 0.0 || q == 0.0) return mean;
  return SampleInverseGaussian(mean, q * q / model.stress_variance_rate, rng);
}

// RUL of one sample: the cumulative stress still needed (closed form at unit stress) and its
// passage time; with drifting multipliers, in `prediction_steps` equal pieces of stress with the
// random walk between them.
double SampleRul(const PrognoserModel& model, dg::ProgressionState s, double scales[2],
                 RandomStream* rng) {
  const dg::ProgressionModel& p = model.progression;
  const double threshold = model.options.end_of_life_severity;
  const dg::Stress unit{1.0, 1.0};
  double q = dg::TimeToSeverity(p, unit, s, scales, threshold);
  if (!std::isfinite(q) || !(model.stress_mean > 0.0)) return kInf;
  const double vol = dg::RateVolatility(p);
  if (vol <= 0.0 || q == 0.0) return PassageTime(model, q, rng);
  const int steps = model.options.prediction_steps;
  const double piece = q / steps;
  const double piece_vol = vol * std::sqrt(piece / model.stress_mean);
  const bool two = dg::NumRateParameters(p) > 1;
  double t = 0.0;
  for (int k = 0; k < 4 * steps && q > piece; ++k) {
    dg::Advance(p, unit, piece, scales, &s);
    t += PassageTime(model, piece, rng);
    scales[0] *= std::exp(piece_vol * rng->Normal());
    if (two) scales[1] *= std::exp(piece_vol * rng->Normal());
    q = dg::TimeToSeverity(p, unit, s, scales, threshold);
    if (!std::isfinite(q)) return kInf;
  }
  return t + PassageTime(model, q, rng);
}

}  // namespace

double SampleInverseGaussian(double mean, double shape, RandomStream* rng) {
  const double nu = rng->Normal();
  const double y = nu * nu;
  const double r = mean / (2.0 * shape);
  const double x =
      mean + mean * r * y - r * std::sqrt(4.0 * mean * shape * y + mean * mean * y * y);
  return rng->Uniform() * (mean + x) <= mean ? x : mean * mean / x;
}

void Predict(const PrognoserModel& model, PrognoserData* d, RulPrediction* out) {
  const int count = model.options.prediction_samples;
  Normalize(d);
  SystematicIndices(d->weight, count, &d->predict_rng, &d->index);
  const double horizon = model.options.horizon > 0.0 ? model.options.horizon : kInf;
  for (int j = 0; j < count; ++j) {
    const int i = d->index[j];
    dg::ProgressionState s;
    s.x = {d->x0[i], d->x1[i]};
    double scales[2] = {d->m0[i], d->m1[i]};
    const double rul = SampleRul(model, s, scales, &d->predict_rng);
    d->rul[j] = rul > horizon ? kInf : rul;
  }
  std::sort(d->rul.begin(), d->rul.end());
  out->time = d->time;
  QuantilesOfSorted(d->rul, &out->quantiles);
}

}  // namespace emaphm::prognostics
