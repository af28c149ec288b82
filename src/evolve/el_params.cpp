#include "sbcorla/evolve/el_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace sbcorla {

namespace {

void rate(const char* what, double v) {
  if (!(v >= 0 && v <= 1)) throw std::invalid_argument(fmt::format("{} must be in [0, 1], got {}", what, v));
}

void positive(const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be > 0, got {}", what, v));
}

void weight(const char* what, double v) {
  if (!(v >= 0) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{} must be >= 0, got {}", what, v));
}

void atLeast(const char* what, long long v, long long min) {
  if (v < min) throw std::invalid_argument(fmt::format("{} must be >= {}, got {}", what, min, v));
}

}  // namespace

void ElParams::validate() const {
  atLeast("population (-p)", population, 2);
  atLeast("individuals selected for reproduction", selected, 2);
  if (selected > population)
    throw std::invalid_argument(
        fmt::format("individuals selected for reproduction ({}) must not exceed the population (-p {})", selected,
                    population));
  atLeast("generations (-g)", generations, 1);
  atLeast("generations without improvement (-j)", noImprovement, 1);
  rate("intra-robot connection rate (-k)", connectRate);
  rate("inter-robot connection rate (-o)", csConnectRate);
  rate("crossover rate (-r)", crossoverRate);
  rate("mutation rate (-m)", mutationRate);
  rate("tournament selection rate (-w)", tournamentRate);
  weight("cost weight (-c)", weightCost);
  weight("complexity weight (-x)", weightComplexity);
  weight("fulfilled-types weight (-q)", weightTypes);
  weight("assigned-robots weight (-u)", weightRobots);
  positive("maximum cost (-d)", maxCost);
  positive("maximum complexity (-y)", maxComplexity);
  positive("maximum fulfilled types (-t)", maxTypes);
  positive("maximum sensor cost (-e)", maxSensorCost);
  if (maxSubteam) atLeast("maximum sub-team size (-a)", *maxSubteam, 1);
  if (maxHelp) atLeast("maximum robots helped (-b)", *maxHelp, 1);
  atLeast("threads", threads, 0);
}

}  // namespace sbcorla
