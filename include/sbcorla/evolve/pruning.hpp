#pragma once
/// @file pruning.hpp
/// @brief EL's pruning (Appendix A.3): the valid team solution an individual stands for.
///
/// Only the individual's connections are used. Incomplete flows (an input of some node
/// left unfed) and flows that reach no goal are dropped; where several complete
/// alternatives feed one input, the cheapest is kept, so that every input is fed exactly
/// once. Partners of relational schemas are decided here, by the links: a node whose
/// output must be about robot p (because it is sent to p, or feeds a node about p) is
/// about p, and a node whose own partner is free (its output is its robot's own) takes a
/// robot that links to it. MSS and MTH are enforced while flows are added, so the result
/// always passes the validator (spec section 3); it may be partial.

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/team.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief A pruned individual: a valid (possibly partial) team solution and its figures.
struct PrunedSolution {
  TeamSolution solution;
  SolutionFigures figures;
  std::size_t fulfilledTypes = 0;  ///< goal edges: required types delivered, over all robots
  bool cut = false;                ///< the stop cut the pruning short: robots after the cut were not tried
  [[nodiscard]] std::size_t complexity() const { return solution.edges.size(); }
};

/// @brief Prunes individuals of one GenomeSpace. Holds scratch memory reused between
/// calls: use one Pruner per thread.
class Pruner {
 public:
  /// @brief `limits` are the MSS and MTH to enforce (normally the team's).
  Pruner(const GenomeSpace& space, TeamLimits limits);
  ~Pruner();
  Pruner(Pruner&&) noexcept;
  Pruner& operator=(Pruner&&) noexcept;

  /// @brief The valid team solution `genome` stands for. Robots are served in two passes,
  /// each in id order: first every required type a robot can obtain without any link,
  /// then, with up to MSS-1 links along a flow, the types still missing. `stop`, when given,
  /// is asked between robots (a thousand robots take seconds); once it says yes the pruning
  /// returns what it served so far, marked `cut`.
  PrunedSolution prune(const Genome& genome, const std::function<bool()>& stop = {});

  /// @brief A state to derive: a schema node, its partner (ignored for a node that takes
  /// none) and the links allowed on a path.
  struct DerivationQuery {
    std::uint32_t node = 0;
    RobotId partner = kNoId;
    int budget = 0;
  };
  /// @brief What the pruning ranks feeds by, for each query in turn with one memo, as the
  /// pruning asks them: the cost of the cheapest derivation using only `genome`'s
  /// connections in which no item (robot, type, subject) is derived from itself; infinity
  /// where there is none. For tests and tools.
  std::vector<double> derivationCosts(const Genome& genome, const std::vector<DerivationQuery>& queries);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbcorla
