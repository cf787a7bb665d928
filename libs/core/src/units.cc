#include "emaphm/core/units.h"

#include <array>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm {

namespace {

struct Entry {
  std::string_view name;
  std::string_view si;
  Dimension dim;
  double scale;
  double offset;
};

constexpr Dimension kLen{1, 0, 0, 0, 0, 0};
constexpr Dimension kMass{0, 1, 0, 0, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0, 0, 0};
constexpr Dimension kCurrent{0, 0, 0, 1, 0, 0};
constexpr Dimension kTemp{0, 0, 0, 0, 1, 0};
constexpr Dimension kAngle{0, 0, 0, 0, 0, 1};
constexpr Dimension kNone{};
constexpr Dimension kForce{1, 1, -2, 0, 0, 0};
constexpr Dimension kTorque{2, 1, -2, 0, 0, 0};  // N m (per radian implied)
constexpr Dimension kVoltage{2, 1, -3, -1, 0, 0};
constexpr Dimension kPower{2, 1, -3, 0, 0, 0};
constexpr Dimension kEnergy{2, 1, -2, 0, 0, 0};
constexpr Dimension kOhm{2, 1, -3, -2, 0, 0};
constexpr Dimension kHenry{2, 1, -2, -2, 0, 0};
constexpr Dimension kSpeed{1, 0, -1, 0, 0, 0};
constexpr Dimension kAccel{1, 0, -2, 0, 0, 0};
constexpr Dimension kAngSpeed{0, 0, -1, 0, 0, 1};
constexpr Dimension kAngAccel{0, 0, -2, 0, 0, 1};
constexpr Dimension kFreq{0, 0, -1, 0, 0, 0};

constexpr double kPi = units::kPi;
constexpr double kG = units::kStandardGravity;

constexpr std::array kUnits = {
    Entry{"1", "1", kNone, 1, 0},          Entry{"", "1", kNone, 1, 0},
    Entry{"%", "1", kNone, 0.01, 0},       Entry{"m", "m", kLen, 1, 0},
    Entry{"mm", "m", kLen, 1e-3, 0},       Entry{"um", "m", kLen, 1e-6, 0},
    Entry{"cm", "m", kLen, 1e-2, 0},       Entry{"kg", "kg", kMass, 1, 0},
    Entry{"g", "kg", kMass, 1e-3, 0},      Entry{"s", "s", kTime, 1, 0},
    Entry{"ms", "s", kTime, 1e-3, 0},      Entry{"us", "s", kTime, 1e-6, 0},
    Entry{"h", "s", kTime, 3600, 0},       Entry{"A", "A", kCurrent, 1, 0},
    Entry{"mA", "A", kCurrent, 1e-3, 0},   Entry{"K", "K", kTemp, 1, 0},
    Entry{"degC", "K", kTemp, 1, 273.15},  Entry{"C", "K", kTemp, 1, 273.15},
    Entry{"rad", "rad", kAngle, 1, 0},     Entry{"deg", "rad", kAngle, kPi / 180, 0},
    Entry{"rev", "rad", kAngle, 2 * kPi, 0}, Entry{"N", "N", kForce, 1, 0},
    Entry{"kN", "N", kForce, 1e3, 0},      Entry{"kgf", "N", kForce, kG, 0},
    Entry{"N*m", "N*m", kTorque, 1, 0},    Entry{"Nm", "N*m", kTorque, 1, 0},
    Entry{"V", "V", kVoltage, 1, 0},       Entry{"mV", "V", kVoltage, 1e-3, 0},
    Entry{"W", "W", kPower, 1, 0},         Entry{"kW", "W", kPower, 1e3, 0},
    Entry{"J", "J", kEnergy, 1, 0},        Entry{"ohm", "ohm", kOhm, 1, 0},
    Entry{"H", "H", kHenry, 1, 0},         Entry{"mH", "H", kHenry, 1e-3, 0},
    Entry{"m/s", "m/s", kSpeed, 1, 0},     Entry{"mm/s", "m/s", kSpeed, 1e-3, 0},
    Entry{"m/s^2", "m/s^2", kAccel, 1, 0}, Entry{"mm/s^2", "m/s^2", kAccel, 1e-3, 0},
    Entry{"rad/s", "rad/s", kAngSpeed, 1, 0},
    Entry{"rpm", "rad/s", kAngSpeed, 2 * kPi / 60, 0},
    Entry{"rad/s^2", "rad/s^2", kAngAccel, 1, 0}, Entry{"Hz", "Hz", kFreq, 1, 0},
    Entry{"kHz", "Hz", kFreq, 1e3, 0},
};

}  // namespace

std::optional<UnitInfo> LookupUnit(std::string_view unit) {
  for (const Entry& e : kUnits) {
    if (e.name == unit) return UnitInfo{std::string(e.si), e.dim, e.scale, e.offset};
  }
  return std::nullopt;
}

double ToSi(double value, std::string_view unit) {
  const auto info = LookupUnit(unit);
  if (!info) throw InputError(fmt::format("unknown unit '{}'", unit));
  return info->scale * value + info->offset;
}

double FromSi(double value_si, std::string_view unit) {
  const auto info = LookupUnit(unit);
  if (!info) throw InputError(fmt::format("unknown unit '{}'", unit));
  return (value_si - info->offset) / info->scale;
}

bool SameDimension(std::string_view a, std::string_view b) {
  const auto ia = LookupUnit(a);
  const auto ib = LookupUnit(b);
  return ia && ib && ia->dimension == ib->dimension;
}

}  // namespace emaphm
