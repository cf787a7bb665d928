#pragma once
// Units: SI internally, everywhere. Files may carry other units; these helpers convert at the
// boundary and let readers check that a channel has the dimension it should.

#include <optional>
#include <string>
#include <string_view>

namespace emaphm {

/// Physical dimension of a unit, as exponents of the SI base units used here.
struct Dimension {
  int m = 0, kg = 0, s = 0, A = 0, K = 0, rad = 0;
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

/// Linear (scale, offset) conversion to SI: si = scale * value + offset.
struct UnitInfo {
  std::string si_unit;  ///< canonical SI unit string ("m", "N", "K", "A", ...)
  Dimension dimension;
  double scale = 1.0;
  double offset = 0.0;
};

/// Looks up a unit string ("mm", "kgf", "degC", "rpm", "A", "1", ...). nullopt if unknown.
[[nodiscard]] std::optional<UnitInfo> LookupUnit(std::string_view unit);
/// Converts to SI. Throws InputError for an unknown unit.
[[nodiscard]] double ToSi(double value, std::string_view unit);
/// Converts from SI to `unit`. Throws InputError for an unknown unit.
[[nodiscard]] double FromSi(double value_si, std::string_view unit);
/// True if both units are known and have the same dimension.
[[nodiscard]] bool SameDimension(std::string_view a, std::string_view b);

namespace units {
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kStandardGravity = 9.80665;       ///< m/s^2 (kgf -> N)
inline constexpr double kStefanBoltzmann = 5.670374419e-8;  ///< W/(m^2 K^4)
inline constexpr double kZeroCelsius = 273.15;            ///< K
inline constexpr double kRpmToRadPerS = 2.0 * kPi / 60.0;
}  // namespace units

}  // namespace emaphm
