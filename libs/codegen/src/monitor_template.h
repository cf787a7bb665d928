#pragma once
// The fixed part of the generated monitor.c: every function mirrors, operation by operation, the
// library code named in its comment, so that both give the same doubles under
// -ffp-contract=off. The constants (EM_*) and the i_eq function are emitted by
// monitor_codegen.cc in front of this text.

namespace emaphm::codegen::internal {

inline constexpr const char* kMonitorBody = R"C(
static double em_max(double a, double b) { return (a < b) ? b : a; }

/* SmoothSign (core/waveforms.h) */
static double em_smooth_sign(double u) { return u / sqrt(1.0 + u * u); }

/* ReflectedLoadTorque (reduced_model.h) */
static double em_reflected(double force, double w) {
  const double tau = EM_SCALE * force;
  return tau * w > 0.0 ? tau / EM_EFFICIENCY_DRIVE : tau * EM_EFFICIENCY_BACK;
}

/* RecursiveEstimator::Sigma */
static double em_sigma(const emaphm_monitor_state* s, int i) {
  const double p = s->p[i * 4 + i];
  return sqrt(p < 0.0 ? 0.0 : p);
}

static void em_rls_reset(emaphm_monitor_state* s) {
  int i;
  for (i = 0; i < 16; ++i) s->p[i] = 0.0;
  s->p[0] = EM_P0_KAPPA;
  s->p[5] = EM_P0_COULOMB;
  s->p[10] = EM_P0_GAIN;
  s->p[15] = EM_P0_BIAS;
  s->theta[0] = 1.0;
  s->theta[1] = 0.0;
  s->theta[2] = 1.0;
  s->theta[3] = 0.0;
  s->samples = 0;
}

/* RecursiveEstimator::Measure */
static void em_measure(emaphm_monitor_state* s, const double phi[4], double y, double sigma) {
  double pphi[4];
  double denom = sigma * sigma;
  double pred = 0.0, innov, inv;
  int i, j;
  for (i = 0; i < 4; ++i) {
    double acc = 0.0;
    for (j = 0; j < 4; ++j) acc += s->p[i * 4 + j] * phi[j];
    pphi[i] = acc;
    denom += phi[i] * acc;
  }
  for (i = 0; i < 4; ++i) pred += phi[i] * s->theta[i];
  innov = y - pred;
  inv = 1.0 / denom;
  for (i = 0; i < 4; ++i) s->theta[i] += pphi[i] * inv * innov;
  for (i = 0; i < 4; ++i) {
    for (j = 0; j < 4; ++j) s->p[i * 4 + j] -= pphi[i] * pphi[j] * inv;
  }
}

/* RecursiveEstimator::Update, on the reduced sample r = (t, theta, x, i_eq, sum_i2, P, T, F). */
static void em_rls_update(emaphm_monitor_state* s, const double r[8], int limited) {
  const int first = s->samples == 0;
  const double dt = first ? 0.0 : r[0] - s->prev_t;
  const double w_raw = first ? 0.0 : (r[1] - s->prev_theta) / dt;
  const double x_enc = EM_SCALE * r[1] + s->position_offset - EM_COMPLIANCE * r[7];
  double a, lambda, phi[4];
  int i, j;
  s->prev_t = r[0];
  s->prev_theta = r[1];
  if (first) {
    s->f_w = s->prev_f_w = 0.0;
    s->f_i = r[3];
    s->f_i2 = r[4];
    s->f_p = r[5];
    s->f_x = r[2];
    s->f_xe = x_enc;
    s->f_temp = r[6];
    s->f_tl = EM_SCALE * r[7];
    s->f_sgn = 0.0;
    s->f_iw = 0.0;
    s->f_dw = 0.0;
    s->samples = 1;
    return;
  }
  a = dt / (EM_FILTER_TIME_CONSTANT + dt);
  s->prev_f_w = s->f_w;
  s->f_w += a * (w_raw - s->f_w);
  s->f_dw = (s->f_w - s->prev_f_w) / dt;
  s->f_sgn += a * (em_smooth_sign(s->f_w / EM_FRICTION_SMOOTHING_SPEED) - s->f_sgn);
  s->f_i += a * (r[3] - s->f_i);
  s->f_i2 += a * (r[4] - s->f_i2);
  s->f_iw += a * (r[3] * w_raw - s->f_iw);
  s->f_p += a * (r[5] - s->f_p);
  s->f_tl += a * (em_reflected(r[7], s->f_w) - s->f_tl);
  s->f_x += a * (r[2] - s->f_x);
  s->f_xe += a * (x_enc - s->f_xe);
  s->f_temp += a * (r[6] - s->f_temp);

  lambda = exp(-dt / EM_FORGETTING_TIME);
  for (i = 0; i < 16; ++i) s->p[i] /= lambda;
  for (i = 0; i < 4; ++i) {
    const double pii = s->p[i * 4 + i];
    const double pmax = i == 0 ? EM_P0_KAPPA : i == 1 ? EM_P0_COULOMB : i == 2 ? EM_P0_GAIN
                                                                                : EM_P0_BIAS;
    if (pii > pmax) {
      const double sc = sqrt(pmax / pii);
      for (j = 0; j < 4; ++j) {
        s->p[i * 4 + j] *= sc;
        s->p[j * 4 + i] *= sc;
      }
    }
  }
  if (!limited && fabs(s->f_w) > EM_MIN_SPEED) {
    const double y =
        EM_INERTIA * s->f_dw + EM_COULOMB * s->f_sgn + EM_VISCOUS * s->f_w + s->f_tl;
    phi[0] = EM_TORQUE_CONSTANT * s->f_i;
    phi[1] = -s->f_sgn;
    phi[2] = 0.0;
    phi[3] = 0.0;
    em_measure(s, phi, y, EM_SIGMA_TORQUE);
  }
  if (!limited) {
    const double res = EM_RESISTANCE_REF * (1.0 + EM_TEMP_COEFFICIENT * (s->f_temp - EM_TEMP_REF));
    phi[0] = res * s->f_i2 + EM_TORQUE_CONSTANT * s->f_iw;
    phi[1] = 0.0;
    phi[2] = 0.0;
    phi[3] = 0.0;
    em_measure(s, phi, s->f_p - EM_BUS_POWER_OFFSET, EM_SIGMA_POWER);
  }
  phi[0] = 0.0;
  phi[1] = 0.0;
  phi[2] = s->f_xe;
  phi[3] = 1.0;
  em_measure(s, phi, s->f_x, EM_SIGMA_POSITION);
}

/* Residuals of the three equations on a bin b = (i_eq, sum_i2, P, T, F, theta, x, w, dw)
   (reduced_model.h TorqueResidual, PowerResidual, PositionResidual with the recursive state). */
static void em_bin_residuals(emaphm_monitor_state* s, const double b[9], int valid) {
  const double kappa = s->theta[0], coulomb = EM_COULOMB + s->theta[1];
  const double gain = s->theta[2], bias = s->theta[3];
  if (valid && fabs(b[7]) > EM_MIN_SPEED) {
    const double r = kappa * EM_TORQUE_CONSTANT * b[0] -
                     (coulomb * em_smooth_sign(b[7] / EM_FRICTION_SMOOTHING_SPEED) +
                      EM_VISCOUS * b[7] + EM_INERTIA * b[8] + em_reflected(b[4], b[7]));
    const double z = r / EM_SCALE_TORQUE;
    s->blk_sq[0] += z * z;
    ++s->blk_n[0];
  }
  if (valid) {
    const double res = EM_RESISTANCE_REF * (1.0 + EM_TEMP_COEFFICIENT * (b[3] - EM_TEMP_REF));
    const double r =
        b[2] - (kappa * (res * b[1] + EM_TORQUE_CONSTANT * b[0] * b[7]) + EM_BUS_POWER_OFFSET);
    const double z = r / EM_SCALE_POWER;
    s->blk_sq[1] += z * z;
    ++s->blk_n[1];
  }
  {
    const double r =
        b[6] - (gain * (EM_SCALE * b[5] + s->position_offset - EM_COMPLIANCE * b[4]) + bias);
    const double z = r / EM_SCALE_POSITION;
    s->blk_sq[2] += z * z;
    ++s->blk_n[2];
  }
}

/* OnboardMonitor::Bin: closes the bin ending at sample (t, theta). */
static void em_bin(emaphm_monitor_state* s, double t, double theta) {
  double b[9];
  int j;
  for (j = 0; j < 7; ++j) b[j] = s->acc[j] * EM_INV_BIN_SAMPLES;
  b[7] = 0.0;
  b[8] = 0.0;
  if (s->bin_count >= 1) {
    b[7] = (theta - s->prev_bin_theta) / (t - s->prev_bin_t);
    b[8] = (b[7] - s->prev_bin_w) / (t - s->prev_bin_t);
    if (s->acc_limited && fabs(b[7]) < EM_STALL_SPEED) { /* EstimateStall, bin by bin */
      ++s->blk_stall_n;
      s->blk_stall_sum +=
          1.0 - (EM_SCALE * fabs(b[4]) / EM_EFFICIENCY_DRIVE + EM_COULOMB) / EM_TORQUE_CAPACITY;
    }
  }
  if (s->bin_count >= 2) em_bin_residuals(s, b, !s->acc_limited);
  s->prev_bin_t = t;
  s->prev_bin_theta = theta;
  s->prev_bin_w = b[7];
  if (s->bin_count < 2) ++s->bin_count;
  for (j = 0; j < 7; ++j) s->acc[j] = 0.0;
  s->acc_n = 0;
  s->acc_limited = 0;
}

/* NormalCdf (detection.h) */
static double em_normal_cdf(double x) { return 0.5 * erfc(-x / EM_SQRT2); }

/* Detector::Step's confidence of indicator i. */
static double em_confidence(const emaphm_monitor_output* o, int i) {
  const double v = o->indicator[i];
  double d, sw, sd, z;
  if (!isfinite(v)) return NAN;
  d = EM_TWO_SIDED(i) ? fabs(v - em_mean(i)) : v - em_mean(i);
  sw = isfinite(o->indicator_sigma[i]) ? o->indicator_sigma[i] : 0.0;
  sd = sqrt(sw * sw + em_stddev(i) * em_stddev(i));
  if (!(sd > 0.0)) return d > em_h(i) ? 1.0 : 0.0;
  z = (d - em_h(i)) / sd;
  return z < -6.0 ? 0.0 : em_normal_cdf(z); /* kConfidenceFloorZ (detection.h) */
}

/* The mode mask and the isolated mode: the active mode of highest confidence, lowest index on
   ties (OnboardMonitor::Check's loop over diagnosis::Mode: 0-3, then the jam, 6, confidence 1). */
static void em_isolate(emaphm_monitor_output* o) {
  double best = -1.0;
  int m;
  o->mode_mask = 0;
  o->isolated_mode = -1;
  for (m = 0; m < 4; ++m) {
    double c;
    if (!o->mode_active[m]) continue;
    o->mode_mask |= 1 << m;
    c = isfinite(o->confidence[m]) ? o->confidence[m] : -0.5;
    if (o->isolated_mode < 0 || c > best) {
      o->isolated_mode = m;
      best = c;
    }
  }
  if (o->jam_active) {
    o->mode_mask |= 1 << 6;
    if (o->isolated_mode < 0 || 1.0 > best) o->isolated_mode = 6;
  }
}

/* ComputeIndicators and Detector::Step (detection.h) on the recursive estimate. */
static void em_detect(emaphm_monitor_state* s, const double rms[3], int settled) {
  emaphm_monitor_output* o = &s->out;
  const double sk = em_sigma(s, 0), sc = em_sigma(s, 1), sg = em_sigma(s, 2), sb = em_sigma(s, 3);
  double r = NAN, cb, cg;
  int i;
  for (i = 0; i < 5; ++i) {
    o->indicator[i] = NAN;
    o->indicator_sigma[i] = NAN;
  }
  if (settled && sk <= EM_MAX_KAPPA_SIGMA) {
    o->indicator[0] = 3.0 * (1.0 - s->theta[0]);
    o->indicator_sigma[0] = 3.0 * sk;
    o->indicator[1] = ((EM_COULOMB + s->theta[1]) - EM_COULOMB) / EM_TORQUE_CAPACITY;
    o->indicator_sigma[1] = sc / EM_TORQUE_CAPACITY;
  }
  if (settled && sg <= EM_MAX_GAIN_SIGMA) {
    o->indicator[2] = s->theta[3];
    o->indicator_sigma[2] = sb;
    o->indicator[3] = s->theta[2] - 1.0;
    o->indicator_sigma[3] = sg;
  }
  for (i = 0; i < 3; ++i) {
    const double x = i == 1 ? rms[i] * EM_POWER_WEIGHT : rms[i];
    if (isfinite(x)) r = isfinite(r) ? em_max(r, x) : x;
  }
  o->indicator[4] = r;
  o->indicator_sigma[4] = 0.0;
  for (i = 0; i < 5; ++i) {
    const double v = o->indicator[i];
    double d;
    int low;
    o->exceed[i] = 0;
    if (!isfinite(v)) {
      o->alarm[i] = s->alarm[i];
      continue;
    }
    d = EM_TWO_SIDED(i) ? fabs(v - em_mean(i)) : v - em_mean(i);
    o->exceed[i] = d > em_h(i);
    low = d < EM_CLEAR_RATIO * em_h(i);
    s->above[i] = o->exceed[i] ? s->above[i] + 1 : 0;
    s->below[i] = low ? s->below[i] + 1 : 0;
    if (!s->alarm[i] && s->above[i] >= EM_PERSISTENCE) s->alarm[i] = 1;
    if (s->alarm[i] && s->below[i] >= EM_PERSISTENCE) s->alarm[i] = 0;
    o->alarm[i] = s->alarm[i];
  }
  o->mode_active[0] = o->alarm[0];
  o->mode_active[1] = o->alarm[1];
  o->mode_active[2] = o->alarm[2] || o->alarm[3];
  o->mode_active[3] = o->alarm[4] && !o->mode_active[0] && !o->mode_active[1] &&
                      !o->mode_active[2];
  o->confidence[0] = em_confidence(o, 0);
  o->confidence[1] = em_confidence(o, 1);
  cb = em_confidence(o, 2);
  cg = em_confidence(o, 3);
  o->confidence[2] = isfinite(cb) && isfinite(cg) ? em_max(cb, cg) : NAN;
  o->confidence[3] = em_confidence(o, 4);
  o->severity[0] = o->indicator[0] - em_mean(0);
  o->severity_sigma[0] = o->indicator_sigma[0];
  o->severity[1] = o->indicator[1] - em_mean(1);
  o->severity_sigma[1] = o->indicator_sigma[1];
  o->severity[2] = o->indicator[2] - em_mean(2);
  o->severity_sigma[2] = o->indicator_sigma[2];
  o->severity[3] = o->indicator[4];
  o->severity_sigma[3] = 0.0;
  o->jam_active = 0;
  o->jam_severity = NAN;
  em_isolate(o);
}

/* OnboardMonitor::ApplyStall (ModeSeparator's stalled-jam rule on the last window's bins) */
static void em_stall(emaphm_monitor_state* s, int identified) {
  emaphm_monitor_output* o = &s->out;
  int32_t n = 0;
  double sum = 0.0, fraction, excess = NAN;
  int stall_window;
  if (s->ring_full) {
    int j;
    for (j = 0; j < EMAPHM_MONITOR_WINDOW_BLOCKS; ++j) {
      n += s->ring_stall_n[j];
      sum += s->ring_stall_sum[j];
    }
  }
  fraction = (double)n / (double)(EMAPHM_MONITOR_WINDOW_BLOCKS * EM_STEP_BINS);
  if (n > 0) excess = sum / n;
  stall_window = s->ring_full && n > 0 && fraction >= EM_STALL_FRACTION && excess > EM_JAM_FRICTION;
  s->stall_above = stall_window ? s->stall_above + 1 : 0;
  s->stall_below = (!stall_window && identified) ? s->stall_below + 1 : 0;
  s->since_residual = o->alarm[4] ? 0 : (s->since_residual < (1 << 30) ? s->since_residual + 1 : (1 << 30));
  if (!s->stall && s->stall_above >= EM_PERSISTENCE) {
    s->stall = 1;
    s->stall_unknown = s->since_residual <= EM_STALL_RESIDUAL_CHECKS;
  }
  if (s->stall && s->stall_below >= EM_PERSISTENCE) s->stall = 0;
  if (!s->stall && s->stall_above == 0) s->stall_peak = 0.0;
  if (stall_window) s->stall_peak = em_max(s->stall_peak, excess);
  if (!s->stall) return;
  o->mode_active[0] = 0;
  o->mode_active[3] = 0;
  if (s->stall_unknown) {
    o->mode_active[1] = 0;
    o->mode_active[3] = 1;
  } else {
    o->jam_active = 1;
    o->mode_active[1] = s->stall_peak <= EM_BEARING_WEAR_MAX && o->alarm[1];
    o->jam_severity = s->stall_peak;
  }
  em_isolate(o);
}

/* OnboardMonitor::Check */
static void em_check(emaphm_monitor_state* s, double t) {
  const int slot = s->slot;
  const int settled = t >= s->t_settled;
  double rms[3];
  int eq;
  for (eq = 0; eq < 3; ++eq) {
    s->ring_sq[slot][eq] = s->blk_sq[eq];
    s->ring_n[slot][eq] = s->blk_n[eq];
    s->blk_sq[eq] = 0.0;
    s->blk_n[eq] = 0;
    rms[eq] = NAN;
  }
  s->ring_stall_n[slot] = s->blk_stall_n;
  s->ring_stall_sum[slot] = s->blk_stall_sum;
  s->blk_stall_n = 0;
  s->blk_stall_sum = 0.0;
  if (++s->slot == EMAPHM_MONITOR_WINDOW_BLOCKS) {
    s->slot = 0;
    s->ring_full = 1;
  }
  if (settled && s->ring_full) {
    for (eq = 0; eq < 3; ++eq) {
      double sq = 0.0;
      int32_t n = 0;
      int j;
      for (j = 0; j < EMAPHM_MONITOR_WINDOW_BLOCKS; ++j) {
        sq += s->ring_sq[j][eq];
        n += s->ring_n[j][eq];
      }
      if (n > 0) rms[eq] = sqrt(sq / n);
    }
  }
  em_detect(s, rms, settled);
  em_stall(s, settled && em_sigma(s, 0) <= EM_MAX_KAPPA_SIGMA);
  s->out.updated = 1;
  ++s->out.checks;
}

void emaphm_monitor_init(emaphm_monitor_state* s) {
  int i, j;
  s->homed = EM_HOMING_TIME > 0.0 ? 0 : 1;
  s->home_sum = 0.0;
  s->home_t_end = 0.0;
  s->t_settled = 0.0;
  s->home_n = 0;
  s->position_offset = EM_POSITION_OFFSET;
  s->skipped = 0;
  s->prev_t = s->prev_theta = 0.0;
  s->f_w = s->f_dw = s->f_sgn = s->f_i = s->f_i2 = s->f_iw = s->f_p = s->f_tl = 0.0;
  s->f_x = s->f_xe = s->f_temp = s->prev_f_w = 0.0;
  em_rls_reset(s);
  for (j = 0; j < 7; ++j) s->acc[j] = 0.0;
  s->acc_n = 0;
  s->acc_limited = 0;
  s->bin_count = 0;
  s->bin_in_step = 0;
  s->prev_bin_t = s->prev_bin_theta = s->prev_bin_w = 0.0;
  s->slot = 0;
  s->ring_full = 0;
  s->blk_stall_n = 0;
  s->blk_stall_sum = 0.0;
  for (j = 0; j < EMAPHM_MONITOR_WINDOW_BLOCKS; ++j) {
    s->ring_stall_n[j] = 0;
    s->ring_stall_sum[j] = 0.0;
  }
  s->stall_above = s->stall_below = s->stall = s->stall_unknown = 0;
  s->since_residual = 1 << 30;
  s->stall_peak = 0.0;
  for (i = 0; i < 3; ++i) {
    s->blk_sq[i] = 0.0;
    s->blk_n[i] = 0;
    for (j = 0; j < EMAPHM_MONITOR_WINDOW_BLOCKS; ++j) {
      s->ring_sq[j][i] = 0.0;
      s->ring_n[j][i] = 0;
    }
  }
  for (i = 0; i < 5; ++i) {
    s->above[i] = s->below[i] = s->alarm[i] = 0;
    s->out.indicator[i] = s->out.indicator_sigma[i] = NAN;
    s->out.exceed[i] = s->out.alarm[i] = 0;
  }
  for (i = 0; i < 4; ++i) {
    s->out.mode_active[i] = 0;
    s->out.confidence[i] = s->out.severity[i] = s->out.severity_sigma[i] = NAN;
    s->out.theta[i] = s->theta[i];
    s->out.theta_sigma[i] = em_sigma(s, i);
  }
  s->out.updated = 0;
  s->out.checks = 0;
  s->out.mode_mask = 0;
  s->out.isolated_mode = -1;
  s->out.jam_active = 0;
  s->out.jam_severity = NAN;
}

const emaphm_monitor_output* emaphm_monitor_step(emaphm_monitor_state* s,
                                                 const emaphm_monitor_sample* in) {
  const double v[12] = {in->t,
                        in->ram_position,
                        in->motor_angle,
                        in->phase_current[0],
                        in->phase_current[1],
                        in->phase_current[2],
                        in->bus_voltage,
                        in->bus_current,
                        in->winding_temperature,
                        in->load_force,
                        in->current_command,
                        in->current_limited};
  double r[8];
  int i, limited;
  s->out.updated = 0;
  for (i = 0; i < 12; ++i) {
    if (!isfinite(v[i])) {
      ++s->skipped;
      return &s->out;
    }
  }
  r[4] = in->phase_current[0] * in->phase_current[0] +
         in->phase_current[1] * in->phase_current[1] +
         in->phase_current[2] * in->phase_current[2];
  r[3] = em_i_eq(in, r[4]);
  if (!s->homed) {
    if (s->home_n == 0) s->home_t_end = in->t + EM_HOMING_TIME;
    if (s->home_n == 0 || in->t <= s->home_t_end) {
      s->home_sum += in->ram_position - EM_SCALE * in->motor_angle + EM_COMPLIANCE * in->load_force;
      ++s->home_n;
      return &s->out;
    }
    s->position_offset = s->home_sum / (double)s->home_n;
    em_rls_reset(s);
    s->homed = 1;
  }
  r[0] = in->t;
  r[1] = in->motor_angle;
  r[2] = in->ram_position;
  r[5] = in->bus_voltage * in->bus_current;
  r[6] = in->winding_temperature;
  r[7] = in->load_force;
  limited = in->current_limited > 0.5;
  if (s->samples == 0) s->t_settled = in->t + EM_SETTLE_TIME;
  em_rls_update(s, r, limited);
  for (i = 0; i < 4; ++i) {
    s->out.theta[i] = s->theta[i];
    s->out.theta_sigma[i] = em_sigma(s, i);
  }
  s->acc[0] += r[3];
  s->acc[1] += r[4];
  s->acc[2] += r[5];
  s->acc[3] += r[6];
  s->acc[4] += r[7];
  s->acc[5] += r[1];
  s->acc[6] += r[2];
  s->acc_limited = s->acc_limited || limited;
  if (++s->acc_n == EM_BIN_SAMPLES) {
    em_bin(s, r[0], r[1]);
    if (++s->bin_in_step == EM_STEP_BINS) {
      s->bin_in_step = 0;
      em_check(s, r[0]);
    }
  }
  return &s->out;
}
)C";

}  // namespace emaphm::codegen::internal
