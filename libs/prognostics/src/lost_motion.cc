// Lost-motion (backlash) indicator (lost_motion.h).
#include "emaphm/prognostics/lost_motion.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "emaphm/core/error.h"

namespace emaphm::prognostics {

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

// Inverse of a symmetric positive-definite 3x3 matrix by cofactors; false if singular.
bool Invert(const Mat3& a, Mat3* inv) {
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  const double scale = std::abs(a[0][0] * a[1][1] * a[2][2]);
  if (!(std::abs(det) > 1e-12 * scale) || scale == 0.0) return false;
  (*inv)[0] = {c00 / det, (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det,
               (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det};
  (*inv)[1] = {c01 / det, (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det,
               (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det};
  (*inv)[2] = {c02 / det, (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det,
               (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det};
  return true;
}

}  // namespace

bool LostMotionOptions::IsValid(std::string* error) const {
  if (!(transmission > 0.0) || !std::isfinite(transmission)) {
    *error = "transmission must be a positive ram travel per motor radian [m/rad]";
    return false;
  }
  if (!(min_force >= 0.0) || !std::isfinite(min_force)) {
    *error = "min_force must be >= 0 [N]";
    return false;
  }
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time)) {
    *error = "settle_time must be >= 0 [s]";
    return false;
  }
  return true;
}

LostMotionEstimate EstimateLostMotion(std::span<const double> time,
                                      std::span<const double> motor_angle,
                                      std::span<const double> ram_position,
                                      std::span<const double> force,
                                      const LostMotionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("lost motion: " + why);
  const std::size_t n = time.size();
  if (motor_angle.size() != n || ram_position.size() != n || force.size() != n) {
    throw InputError("lost motion: time, motor angle, ram position and force differ in length");
  }
  LostMotionEstimate out;
  // Rows used: |F| >= min_force and settled after the last sign change.
  std::vector<std::size_t> rows;
  double last_reversal = -std::numeric_limits<double>::infinity();
  int last_sign = 0, on_flank[2] = {0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(force[i]) || !std::isfinite(motor_angle[i]) ||
        !std::isfinite(ram_position[i])) {
      continue;
    }
    if (std::abs(force[i]) < options.min_force) continue;
    const int sign = force[i] > 0.0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) {
      last_reversal = time[i];
      ++out.reversals;
    }
    last_sign = sign;
    if (time[i] - last_reversal < options.settle_time) continue;
    rows.push_back(i);
    ++on_flank[sign > 0];
  }
  constexpr int kMinPerFlank = 10;
  if (out.reversals == 0 || on_flank[0] < kMinPerFlank || on_flank[1] < kMinPerFlank) {
    throw InputError(fmt::format(
        "lost motion: the check needs a reversing load (|F| >= {} N on both flanks, at least {} "
        "settled samples each); it has {} reversals, {} / {} samples",
        options.min_force, kMinPerFlank, out.reversals, on_flank[1], on_flank[0]));
  }
  const double r = options.transmission;
  const auto row = [&](std::size_t i, double* a) {
    a[0] = 1.0;
    a[1] = force[i];
    a[2] = force[i] > 0.0 ? 0.5 : -0.5;  // coefficient is b itself
    return r * motor_angle[i] - ram_position[i];
  };
  Mat3 ata{};
  std::array<double, 3> aty{};
  double a[3];
  for (const std::size_t i : rows) {
    const double y = row(i, a);
    for (int p = 0; p < 3; ++p) {
      aty[p] += a[p] * y;
      for (int q = 0; q < 3; ++q) ata[p][q] += a[p] * a[q];
    }
  }
  Mat3 inv;
  if (!Invert(ata, &inv)) {
    throw InputError("lost motion: the force does not vary on a flank (compliance not separable)");
  }
  double c[3] = {0.0, 0.0, 0.0};
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) c[p] += inv[p][q] * aty[q];
  double ss = 0.0, lag = 0.0, prev = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double e = row(rows[k], a) - (c[0] * a[0] + c[1] * a[1] + c[2] * a[2]);
    ss += e * e;
    if (k > 0 && rows[k] == rows[k - 1] + 1) lag += e * prev;
    prev = e;
  }
  const double m = static_cast<double>(rows.size());
  const double rho = ss > 0.0 ? std::clamp(lag / ss, 0.0, 0.999) : 0.0;
  const double s2 = ss / (m - 3.0);
  out.offset = c[0];
  out.compliance = c[1];
  out.backlash = c[2];
  out.sigma = std::sqrt(s2 * inv[2][2] * (1.0 + rho) / (1.0 - rho));
  out.samples = static_cast<int>(rows.size());
  return out;
}

}  // namespace emaphm::prognostics
