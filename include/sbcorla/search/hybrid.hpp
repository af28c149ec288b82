#pragma once
/// @file hybrid.hpp
/// @brief The hybrid anytime portfolio of the dissertation's Figure 4.6: several searches
/// run in parallel threads on the same problem under the same time limit and
/// cancellation; every improvement of the best so far is reported with its source; the
/// answer is the best of the members' answers in the order of solutions, so it is never
/// worse than any member's. A member that proves optimality stops the others.

#include <cstdint>
#include <string>
#include <vector>

#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief Parameters of the portfolio.
struct HybridParams {
  /// Members by registry name; "eca" takes part only when `repository` names an existing
  /// file. Default: CA, RA, the sensor-set local search, EL (one evaluation thread), the
  /// exact solver (which takes the others' best solution as its start once its model is
  /// built, and leaves the sensor search to that member), and ECA when a repository is
  /// given.
  std::vector<std::string> members{"ca", "ra", "sensors", "el", "eca", "exact"};
  std::string repository;  ///< SQLite repository for ECA (empty: no ECA)
  std::uint64_t seed = 1;  ///< for the stochastic members
  double gap = 0;          ///< the exact member's relative gap
  std::string startFile;   ///< a solution file the exact member starts from (empty: none)
  void validate() const;
};

class HybridSolver final : public Solver {
 public:
  explicit HybridSolver(HybridParams params = {});
  [[nodiscard]] std::string_view name() const override { return "hybrid"; }
  /// @brief Stats: `best_from` (member), `improvements` log (time, source, assigned,
  /// cost) and `members` (each one's status, figures and first-solution time).
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  HybridParams params_;
};

}  // namespace sbcorla
