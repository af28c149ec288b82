#pragma once
/// @file warm_started_exact.hpp
/// @brief `--algo exact` on its own: the exact solver (exact/exact_solver.hpp) fed with
/// starts by other searches, in sequence. CA's orderings (then RA's, when CA serves fewer
/// than every robot) give the first incumbent, unless a start is given; the sensor-set
/// local search improves it; the exact solver receives the best through its incumbent
/// source, as it does in the portfolio; when the exact solver ends early without reaching
/// the gap asked for (its flows could not all be enumerated), the sensor search gets the
/// time left. Run as a portfolio member (an incumbent source set), it is the exact solver
/// alone: the other members provide the starts.

#include <cstdint>

#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of the exact solver and of its warm starts.
struct WarmStartParams {
  WarmStartParams() = default;
  /// @brief The exact solver's parameters, with the default warm starts.
  WarmStartParams(ExactParams exactParams) : exact(std::move(exactParams)) {}  // NOLINT(google-explicit-constructor)

  ExactParams exact;
  /// Without a start, CA with this many orderings gives the first incumbent, so that a run
  /// the MILP cannot finish still answers (0: no CA).
  std::uint64_t warmStartTrials = 2000;
  /// When CA's orderings serve fewer than every robot (application D, where CA serves the
  /// needy robots last), RA with this many random orderings (seeded) tries too (0: no).
  std::uint64_t warmStartRandomTrials = 1000;
  /// Of the time left, the most CA and RA may take together.
  double warmStartShare = 0.1;
  std::uint64_t seed = 1;  ///< RA's seed, and the sensor search's
  /// The sensor-set local search improves the start with this many CA orderings and as many
  /// RA ones per sensor set (0: no), for at most `sensorSearchShare` of the time left.
  std::uint64_t sensorSearchTrials = 50;
  double sensorSearchShare = 0.1;
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of `--algo exact` (the exact solver's keys and the warm starts').
const ParamTable<WarmStartParams>& warmStartParamTable();

class WarmStartedExactSolver final : public Solver {
 public:
  explicit WarmStartedExactSolver(WarmStartParams params = {});
  [[nodiscard]] std::string_view name() const override { return "exact"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override { return exactSummary(result); }
  /// @brief Its proofs are the exact solver's.
  [[nodiscard]] bool provesUnderMinSuccess() const override { return true; }
  /// @brief The caller provides the incumbents: no warm starts of its own.
  void setIncumbentSource(IncumbentSource source) override { external_ = std::move(source); }
  /// @brief Stats: the exact solver's, with `sensor_sets` (sensor sets the warm starts judged).
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  /// @brief The exact solver's (its warm start, CA and the sensor search, always fits).
  [[nodiscard]] std::optional<std::string> cannotFit(const Problem& problem,
                                                     const ResourceBudget& budget) const override {
    return ExactSolver(params_.exact).cannotFit(problem, budget);
  }

 private:
  WarmStartParams params_;
  IncumbentSource external_;
};

}  // namespace sbcorla
