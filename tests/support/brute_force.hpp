#pragma once
// An exhaustive optimiser for TINY problems, used by tests as an independent reference
// ("brute force") for the solvers. It shares no code with them: it grows every valid
// solution graph from the goal demands (spec section 3) and keeps the first one in the
// order of solutions, checking each candidate with sbcorla::validate().

#include <cstdint>
#include <optional>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::test {

struct BruteForceResult {
  std::optional<TeamSolution> best;  ///< nullopt only with requireComplete and no complete solution
  SolutionFigures figures;           ///< figures of `best` (default when there is none)
  std::uint64_t explored = 0;        ///< search nodes visited
  bool exhausted = true;             ///< false when `budget` stopped the search (best may then not be optimal)
  std::uint64_t candidates = 0;      ///< finished graphs handed to validate()
  std::uint64_t rejected = 0;        ///< of those, the ones validate() refused (0 unless the search has a bug)
};

/// The best valid solution in the order of spec section 3 (more assigned robots, then lower
/// cost, then higher success probability) among ALL valid solutions. With
/// `requireComplete`, only complete solutions count (best is nullopt when none exists);
/// without, the empty solution is the fallback. `budget` bounds the number of search nodes;
/// when it is hit, exhausted=false.
///
/// Method: every valid solution has no idle node, and among solutions serving the same
/// robots the best one has goal edges only for assigned robots (dropping a partial goal's
/// edges and the nodes left idle keeps every rule and does not raise the cost). So for a
/// target set S of robots (all robots for requireComplete, else sets from the largest size
/// down, stopping at the first size with a solution) the search opens one demand per (robot
/// in S, required type) and, for the most constrained open demand, branches over every way
/// to feed it: reuse an existing node with that output about that subject, a new plain
/// instance (every partner), or a new receive node (every sender, reusing or creating its
/// send node). Branches are cut when the partial cost exceeds the best cost found, when
/// MTH or MSS is already broken (links and ancestries only grow), on a cycle, and when a
/// demand cannot be fed at all (static reachability of (robot, type, subject)). Under a
/// task's min_success, a finished graph counts only when its figures assign every target
/// (a target below the floor is served, if at all, by the search for a smaller set).
BruteForceResult bruteForceOptimum(const Problem& problem, bool requireComplete, std::uint64_t budget = 50'000'000);

}  // namespace sbcorla::test
