#pragma once
/// @file asymtre.hpp
/// @brief The two ASyMTRe searches the dissertation compares against: CA (Algorithm 1,
/// greedy over robot orderings) and RA (Algorithm 2, random choices), both anytime.

#include <cstdint>
#include <memory>
#include <optional>

#include "sbcorla/search/potential_solution.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of CA (defaults: every ordering, until the termination stops it).
struct CaParams {
  std::uint64_t trials = 0;  ///< orderings to evaluate; 0 = all n!
  PotentialOptions potential;
  /// A valid partial solution to complete (ECA v.2: what chunks served): its served robots
  /// stay as they are, the others are ordered and served from schemas, reusing its nodes.
  std::optional<TeamSolution> base;
  /// The problem's potential solutions, listed before with the same `potential` options
  /// (they depend on the schemas, sensors, limits and task only, not on the robots): used
  /// instead of listing them again (the online repair keeps them across events).
  std::shared_ptr<const std::vector<PotentialSolution>> potentials{};
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief Parameters of RA.
struct RaParams {
  std::uint64_t seed = 1;
  std::uint64_t trials = 10000;  ///< random orderings to evaluate (>= 1)
  /// While no ordering serves every robot: the share of orderings, in [0,1], that put the
  /// robots the best ordering left unserved first (a squeaky wheel), the others in its order.
  double unservedFirst = 0.5;
  PotentialOptions potential;
  void validate() const;
};

/// @brief The parameter tables of CA (`trials`, `max_local_nodes`) and RA (`trials`,
/// `seed`, `max_local_nodes`).
const ParamTable<CaParams>& caParamTable();
const ParamTable<RaParams>& raParamTable();

/// @brief Centralized ASyMTRe. Robots start in ascending order of their number of
/// schemas; each robot in turn takes, among its potential solutions that can be assigned
/// now (helpers tried less capable first), the one that adds the least cost; the next
/// ordering is the next permutation (lexicographic). Orderings that share a prefix
/// reuse its assignment, and all orderings past a prefix that already failed are skipped
/// (they fail too), which changes speed, not answers.
class CaSolver final : public Solver {
 public:
  explicit CaSolver(CaParams params = {});
  [[nodiscard]] std::string_view name() const override { return "ca"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  CaParams params_;
};

/// @brief Randomized ASyMTRe: random orderings, and each robot takes the first
/// assignable potential solution in a random order. Reproducible by seed.
class RaSolver final : public Solver {
 public:
  explicit RaSolver(RaParams params = {});
  [[nodiscard]] std::string_view name() const override { return "ra"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  RaParams params_;
};

}  // namespace sbcorla
