#pragma once
// Duty cycles drawn from an operating envelope (docs/diagnosis.md §11): per unit, a position
// profile (sine, chirp or trapezoidal moves with dwell), a rectangular load and an ambient
// temperature, each drawn from the unit's own named random streams, so that a campaign of
// drawn duty cycles is reproducible from its seeds and never depends on scheduling order.
//
// For the unit with seed k (streams RandomStream(k, "envelope.<name>")):
//   shape      sine / chirp / trapezoid with the probabilities of `shapes`        ("shape")
//   position   amplitude A ~ U[A_lo, A_hi], frequency f ~ U[f_lo, f_hi] (chirp: f0, f1 both),
//              redrawn until the peak ram speed is within max_velocity:            ("position")
//                sine  2 pi f A,  chirp 2 pi max(f0, f1) A,
//                trapezoid 2 A / t_move with t_move = (1 - dwell) / (2 f), dwell ~ U[d_lo, d_hi]
//              sine    x = offset + A sin(2 pi f t)
//              chirp   x = offset + A sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), T = duration
//              trapezoid: from offset up to offset + A, dwell, down to offset - A, dwell, ...
//                (ramps of constant speed; a table profile)
//   load       low ~ U[low], high = low + U[rise], period ~ U[period], duty ~ U[duty] ("load")
//   ambient    bed.ambient_temperature ~ U[ambient]                                 ("ambient")
//   ranges     any further scenario key ~ U[lo, hi] (e.g. a fault's severity)  ("range.<key>")
// The draw is returned as `--set` overrides of the base scenario.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace emaphm::workflow {

struct DutyCycleEnvelope {
  std::string file;  ///< the envelope file (messages)
  /// Probabilities of the position shapes sine, chirp, trapezoid (normalised on use).
  std::array<double, 3> shape_weights = {1.0, 0.0, 0.0};
  double offset = 0.05;                             ///< [m] centre of the motion
  std::array<double, 2> amplitude = {0.01, 0.035};  ///< [m]
  std::array<double, 2> frequency = {0.2, 0.7};     ///< [Hz]
  double max_velocity = 0.12;                       ///< [m/s] peak ram speed of the command
  std::array<double, 2> dwell = {0.1, 0.4};  ///< [1] trapezoid: dwell fraction of a half cycle
  std::array<double, 2> load_low = {0.0, 3000.0};      ///< [N]
  std::array<double, 2> load_rise = {1500.0, 8000.0};  ///< [N] high - low
  std::array<double, 2> load_period = {2.0, 8.0};      ///< [s]
  std::array<double, 2> load_duty = {0.3, 0.7};        ///< [1]
  std::array<double, 2> ambient = {293.15, 293.15};    ///< [K]
  /// Further uniform draws of scenario keys (dotted `--set` keys), in file order.
  std::vector<std::pair<std::string, std::array<double, 2>>> ranges;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Loads an envelope file (format: emaphm-duty-cycle-envelope; every key checked). Throws
/// InputError naming file:line:column and key.
[[nodiscard]] DutyCycleEnvelope LoadDutyCycleEnvelope(const std::string& path);

/// Parses `--draw` specs "KEY=LO:HI" (LO <= HI) into envelope ranges; throws InputError.
[[nodiscard]] std::vector<std::pair<std::string, std::array<double, 2>>> ParseRangeDraws(
    const std::vector<std::string>& specs);

/// One drawn duty cycle.
struct DrawnDutyCycle {
  std::string description;             ///< one line: shape, amplitude, frequency, load, ambient
  std::vector<std::string> overrides;  ///< "key=value" (profiles.position, profiles.load, ...)
};

/// The duty cycle of the unit with `seed`, for a run of `duration` seconds.
[[nodiscard]] DrawnDutyCycle DrawDutyCycle(const DutyCycleEnvelope& envelope, uint64_t seed,
                                           double duration);

}  // namespace emaphm::workflow
