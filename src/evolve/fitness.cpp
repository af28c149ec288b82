#include "sbcorla/evolve/fitness.hpp"

#include <algorithm>

namespace sbcorla {

namespace {
double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
}  // namespace

FitnessValue fitness(const ElParams& p, const FitnessInputs& in) {
  FitnessValue f;
  const auto x = static_cast<double>(in.complexity);
  const auto q = static_cast<double>(in.fulfilledTypes);
  f.costExceeded = in.cost > p.maxCost;
  f.complexityExceeded = x > p.maxComplexity;
  f.typesExceeded = q > p.maxTypes;
  const double robots = in.robots == 0 ? 0.0 : static_cast<double>(in.assigned) / static_cast<double>(in.robots);
  f.value = p.weightCost * (1 - clamp01(in.cost / p.maxCost)) +
            p.weightComplexity * (1 - clamp01(x / p.maxComplexity)) + p.weightTypes * clamp01(q / p.maxTypes) +
            p.weightRobots * clamp01(robots);
  return f;
}

}  // namespace sbcorla
