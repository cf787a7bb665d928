#pragma once
// The prognoser: a particle filter over a progression's damage state and the unit's rate
// multipliers, and the prediction of the time at which the severity reaches the end-of-life
// threshold under the expected future use.
//
// Model/data split (Pinocchio): a PrognoserModel is built once (the progression law, the
// expected use, the options); a PrognoserData holds the preallocated particles and workspace.
// Initialize, Propagate, Update and Predict are free functions over the two; after
// construction of the data none of them allocates (tested with a counting operator new).
//
// Filter (sequential importance resampling; Gordon, Salmond and Smith 1993):
//   particle i: damage state x_i (degradation/progression.h) and multipliers m_i,k
//   prior       ln m_i,k ~ N(0, scatter_k^2)         (the law's between-unit scatter)
//   transition  x_i <- exact law step over dt at the interval's stress, with m_i;
//               ln m_i,k += volatility sqrt(dt) N(0, 1)   (the law's in-service drift)
//   likelihood  ln w_i += -(y - h(x_i))^2 / (2 s^2),  s = max(min_sigma, sigma_scale sigma)
//   resampling  systematic, when the effective sample size 1 / sum w_i^2 < resample_threshold N;
//               then the Liu-West (2001) shrinkage kernel on z = (ln x_k for the positive
//               state components, ln m_k), per group of particles with the same positive
//               components: z_i <- a z_i + (1 - a) mean + sqrt(1 - a^2) L eps, L L^T the
//               group's covariance, a = (3 delta - 1) / (2 delta). It keeps the mean and
//               covariance of the cloud while renewing its support, for the parameters and
//               for the state (an inter-turn short's initiation time is only in its state).
// Prediction: S samples drawn systematically from the weighted particles. For each, the
// cumulative driving stress Q* still needed to reach the threshold is the closed form
// degradation::TimeToSeverity at unit stress (progression.h, "stress time"). The future use is
// missions of length tau drawn from the usage mix, so the cumulative stress is, over many
// missions, a Brownian motion with drift mu (the mean stress) and variance rate
// v = tau sigma_s^2 (degradation::DrivingStressVariance), and its first passage to Q* is
// inverse Gaussian: RUL ~ IG(Q* / mu, Q*^2 / v) (Q* / mu exactly when tau = 0). When the
// volatility is > 0 the path is split into `prediction_steps` equal pieces of stress with the
// random walk between them (the passage times of the pieces add). The RUL samples are sorted
// and summarised by quantiles (metrics.h).
// Randomness: two named streams seeded from `seed` ("prognoser.filter",
// "prognoser.predict"), so results are deterministic and a prediction does not change the
// filter's later draws.

#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/core/random.h"
#include "emaphm/degradation/progression.h"
#include "emaphm/prognostics/metrics.h"

namespace emaphm::prognostics {

/// What is known about the unit when tracking starts.
struct InitialState {
  double severity = 0.0;             ///< mean severity at the first time
  double severity_sigma = 0.0;       ///< its standard deviation (truncated at 0)
  double consumed_life = 0.0;        ///< insulation: mean consumed life D
  double consumed_life_sigma = 0.0;  ///< its standard deviation (truncated at 0)
};

struct PrognoserOptions {
  int particles = 1000;
  int prediction_samples = 1000;
  double end_of_life_severity = 0.0;  ///< threshold of h(x) (required, > 0)
  double resample_threshold = 0.5;    ///< [1] resample when ESS < this x particles
  double parameter_discount = 0.98;   ///< [1] Liu-West delta in (1/3, 1]; 1 = no kernel
  double horizon = 0.0;               ///< [s] RUL beyond this is +inf; 0 = unbounded
  int prediction_steps = 16;          ///< segments per sample when the volatility is > 0
  double sigma_scale = 1.0;           ///< [1] multiplies the measurement sigma
  double min_sigma = 0.0;             ///< floor of the measurement sigma (severity unit)
  uint64_t seed = 1;
  InitialState initial;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// The fixed part: progression law, expected future stress, options.
struct PrognoserModel {
  degradation::ProgressionModel progression;
  degradation::Stress expected_stress;  ///< mean over the usage mix
  double stress_mean = 0.0;             ///< mu: mean driving stress
  double stress_variance_rate = 0.0;    ///< v = tau sigma_s^2 [stress^2 s]
  PrognoserOptions options;
};

/// Validates and builds the model; throws InputError naming the invalid value.
[[nodiscard]] PrognoserModel MakePrognoserModel(const degradation::ProgressionModel& progression,
                                                const degradation::Usage& expected_usage,
                                                const PrognoserOptions& options);

/// The varying part: particles (structure of arrays), workspace, random streams.
struct PrognoserData {
  explicit PrognoserData(const PrognoserModel& model);

  double time = 0.0;  ///< [s] time the particles represent
  int updates = 0;    ///< measurements used
  int skipped = 0;    ///< measurements skipped (non-finite value or sigma)
  int resamplings = 0;
  std::vector<double> x0, x1;      ///< damage state per particle
  std::vector<double> m0, m1;      ///< rate multipliers per particle
  std::vector<double> log_weight;  ///< unnormalised
  std::vector<double> weight;      ///< normalised (valid after Normalize)
  std::vector<double> scratch[4];  ///< resampling copies
  std::vector<int> index;          ///< resampling / sample indices
  std::vector<double> rul;         ///< prediction samples [s]
  RandomStream filter_rng, predict_rng;
};

/// Draws the prior particles at time t0.
void Initialize(const PrognoserModel& model, PrognoserData* data, double t0);

/// Advances every particle to time t (>= data->time) at constant `stress`.
void Propagate(const PrognoserModel& model, PrognoserData* data, double t,
               const degradation::Stress& stress);

/// Propagates to t at `stress`, then weighs by the measurement y with one-sigma `sigma` and
/// resamples if needed. A non-finite y or sigma, or a sigma that is 0 after the floor, only
/// propagates (counted in data->skipped).
void Update(const PrognoserModel& model, PrognoserData* data, double t, double y, double sigma,
            const degradation::Stress& stress);
/// The same at the model's expected stress.
void Update(const PrognoserModel& model, PrognoserData* data, double t, double y, double sigma);

/// Weighted mean and standard deviation of the severity and of ln m_k, and the ESS.
struct FilterEstimate {
  double severity_mean = 0.0, severity_sd = 0.0;
  double log_rate_mean[degradation::kMaxRateParameters] = {};
  double log_rate_sd[degradation::kMaxRateParameters] = {};
  double effective_sample_size = 0.0;
};
[[nodiscard]] FilterEstimate Estimate(const PrognoserModel& model, const PrognoserData& data);

/// The RUL distribution at data->time (out->time = data->time). Uses the data's workspace.
void Predict(const PrognoserModel& model, PrognoserData* data, RulPrediction* out);

/// A draw from the inverse Gaussian IG(mean, shape) (Michael, Schucany and Haas 1976):
/// mean `mean`, variance mean^3 / shape.
[[nodiscard]] double SampleInverseGaussian(double mean, double shape, RandomStream* rng);

}  // namespace emaphm::prognostics
