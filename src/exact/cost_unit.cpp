#include "cost_unit.hpp"

#include <cmath>
#include <cstdint>
#include <numeric>

namespace sbcorla::detail {

namespace {
constexpr double kScale = 1e6;
}

double costUnit(const Team& team) {
  std::int64_t unit = 0;
  const auto add = [&](double cost) {
    const double scaled = cost * kScale;
    const double rounded = std::round(scaled);
    if (!std::isfinite(scaled) || std::abs(scaled - rounded) > 1e-3) return false;  // off by more than 1e-9
    unit = std::gcd(unit, static_cast<std::int64_t>(std::abs(rounded)));
    return true;
  };
  for (const Schema& s : team.schemas())
    if (!add(s.cost)) return 0;
  for (const Sensor& s : team.sensors())
    if (!add(s.cost)) return 0;
  return static_cast<double>(unit) / kScale;
}

double roundUpToUnit(double bound, double unit) {
  if (!(unit > 0) || !std::isfinite(bound)) return bound;
  const double slack = 1e-9 * std::max(1.0, std::abs(bound));
  return std::ceil((bound - slack) / unit) * unit;
}

}  // namespace sbcorla::detail
