#pragma once
// Random small problems and a constructor of random solutions that are valid by
// construction (every rule of spec section 3 is respected as the graph is grown), for
// property tests of the validator and, later, of the solvers.

#include <cstdint>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla::test {

struct RandomProblemOptions {
  int minRobots = 3, maxRobots = 6;
  int minTypes = 3, maxTypes = 5;
};

/// A random team (sensors, self/other types, producers, relational schemas, communication
/// schemas, robots with random sensors) and a task of 1-2 types.
Problem randomProblem(Rng& rng, const RandomProblemOptions& options = {});

/// The same from a fresh generator seeded with `stream`, with `minRobots`-`maxRobots`
/// robots and the other options at their defaults (the solver tests' loops).
Problem randomProblem(std::uint64_t stream, int minRobots, int maxRobots);

/// A random valid solution: robots are served in random order, each within a random
/// sub-team of at most MSS robots, sharing earlier nodes where that keeps every rule.
/// May serve no robot when the team cannot.
TeamSolution randomValidSolution(const Problem& problem, Rng& rng, int maxDepth = 4);

}  // namespace sbcorla::test
