#pragma once
/// @file fitness.hpp
/// @brief EL's fitness (spec section 6): cost and complexity as penalties, fulfilled
/// types and assigned robots as rewards, each ratio clamped to [0, 1].

#include <cstddef>

#include "sbcorla/evolve/el_params.hpp"

namespace sbcorla {

/// @brief What the fitness of a (pruned) team solution is computed from.
struct FitnessInputs {
  double cost = 0;                 ///< c: cost of the solution
  std::size_t complexity = 0;      ///< x: number of edges
  std::size_t fulfilledTypes = 0;  ///< q: goal edges (required types delivered)
  std::size_t assigned = 0;        ///< u: robots with every required type
  std::size_t robots = 0;          ///< n
};

/// @brief The fitness and which normalising maxima the inputs exceeded.
struct FitnessValue {
  double value = 0;
  bool costExceeded = false;        ///< c > MAX_COST (-d)
  bool complexityExceeded = false;  ///< x > MAX_COMPLEXITY (-y)
  bool typesExceeded = false;       ///< q > MAX_UTILITY (-t)
};

/// @brief F = w_c(1 - c/c_max) + w_x(1 - x/x_max) + w_q(q/q_max) + w_u(u/n).
FitnessValue fitness(const ElParams& params, const FitnessInputs& in);

}  // namespace sbcorla
