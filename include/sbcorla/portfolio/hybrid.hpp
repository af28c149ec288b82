#pragma once
/// @file hybrid.hpp
/// @brief The hybrid anytime portfolio of the dissertation's Figure 4.6: several searches
/// run in parallel threads on the same problem under the same time limit and
/// cancellation; every improvement of the best so far is reported with its source; the
/// answer is the best of the members' answers in the order of solutions, so it is never
/// worse than any member's. A member that proves optimality stops the others. Members are
/// built from the registry and reached only through the Solver interface: each gets the
/// portfolio's parameters that its table has (seed, gap, start, prior_strength), its entry's
/// member parameters, then its own (`NAME.KEY`), the portfolio's store when it uses one, and
/// the portfolio's best solution as its incumbent source.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of the portfolio.
struct HybridParams {
  /// Members by registry name; a member that requires a store (ECA, ERA, ECA3) takes part
  /// only when the portfolio has one. Default: CA, RA, the sensor-set local search, EL (one
  /// evaluation thread), ECA and ECA3 when a store is given, and the exact solver (which
  /// takes the others' best solution as its start once its flows are enumerated).
  std::vector<std::string> members{"ca", "ra", "sensors", "el", "eca", "eca3", "exact"};
  std::uint64_t seed = 1;     ///< for the stochastic members
  double gap = 0;             ///< the exact member's relative gap
  std::string startFile;      ///< a solution file the exact member starts from (empty: none)
  double priorStrength = 10;  ///< the chunk searches' prior strength against chunk records
  /// Each member's own parameters by member name (`--set ra.unserved_first=0.3`: {"ra":
  /// {"unserved_first": 0.3}}), applied over what the portfolio passes it.
  nlohmann::json memberParams = nlohmann::json::object();
  void validate() const;
};

/// @brief The parameter table of the portfolio.
const ParamTable<HybridParams>& hybridParamTable();

class HybridSolver final : public Solver {
 public:
  /// @brief `store` (may be null) goes to the members that use one.
  explicit HybridSolver(HybridParams params = {}, std::shared_ptr<LearnedStore> store = nullptr);
  [[nodiscard]] std::string_view name() const override { return "hybrid"; }
  /// @brief Its proofs and bounds are its members', each guarded by the registry.
  [[nodiscard]] bool provesUnderMinSuccess() const override { return true; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  /// @brief Stats: `best_from` (member), `improvement_log` (time, source, assigned,
  /// cost) and `members` (each one's status, figures and first-solution time); the bound
  /// of the members' bounds that holds for the best (with `cost_lower_bound` and `gap`).
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  /// @brief A caller's incumbent (a warm start) becomes the shared best the members start
  /// from and must beat (source "start").
  void setIncumbentSource(IncumbentSource source) override { start_ = std::move(source); }

 private:
  HybridParams params_;
  std::shared_ptr<LearnedStore> store_;
  IncumbentSource start_;
};

}  // namespace sbcorla
