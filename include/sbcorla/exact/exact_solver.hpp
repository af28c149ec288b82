#pragma once
/// @file exact_solver.hpp
/// @brief The exact optimiser: chooses among every flow of every (robot, required type)
/// (flow_enumeration.hpp) with a MILP solved by CBC, and proves the order of solutions
/// (spec section 3) when the enumeration is complete and CBC closes the gap.
///
/// Model: a binary per flow, per placed node (an instance with its feeds) and per
/// (robot, sensor); each (robot, type) takes at most one flow; a robot is assigned when
/// every type has one; a placed node is on when a chosen flow uses it (aggregated per
/// (robot, type)); at most one placed node per instance (exactly-one feeding, hence
/// acyclicity, across flows); sensors paid once per robot; MSS through per-goal robot
/// indicators; MTH through per-pair link indicators. Stage 1 maximises assigned robots
/// and minimises cost at once (a weight above every possible cost); stage 2 maximises the
/// success probability (sum of log-successes) at that cost.
///
/// Anytime: a start solution (`ExactParams::start`, or the incumbent source a portfolio
/// sets) is reported at once and becomes CBC's cutoff; the enumeration gets at most
/// `enumerationShare` of the time left; the result carries the proven bound and gap.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "sbcorla/exact/flow_enumeration.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief Parameters of the exact solver.
struct ExactParams {
  FlowLimits limits;
  double gap = 0;                      ///< relative cost gap at which CBC may stop (0: prove optimality)
  double enumerationShare = 0.5;       ///< of the time left, the most the enumeration may take
  std::optional<TeamSolution> start;   ///< a valid solution to start from (e.g. another solver's)
  std::string startFile;               ///< or a solution file (spec section 4) to start from
  /// Without a start, CA with this many orderings gives the first incumbent, so that a
  /// run the MILP cannot finish still answers (0: no warm start).
  std::uint64_t warmStartTrials = 2000;
  /// Of the time limit, the most the warm starts (CA, then RA) may take together.
  double warmStartShare = 0.1;
  /// When CA's orderings serve fewer than every robot (application D, where CA serves the
  /// needy robots last), RA with this many random orderings (seeded) tries too (0: no).
  std::uint64_t warmStartRandomTrials = 1000;
  std::uint64_t seed = 1;              ///< RA's seed for that warm start (and the sensor search's)
  /// Then the sensor-set local search (search/sensor_search.hpp) improves the start, with
  /// this many CA orderings and as many RA ones per sensor set (0: no), for at most
  /// `sensorSearchShare` of the time limit (it ends sooner at a settled local optimum).
  std::uint64_t sensorSearchTrials = 50;
  double sensorSearchShare = 0.1;
  /// When the flows are complete and the incumbent serves every robot, a Lagrangian bound
  /// (the volume algorithm) runs first, for at most this share of the time left (0: no);
  /// it bounds the cost where the LP is too slow, and removes the flows it proves useless.
  double lagrangianShare = 0.3;
  std::uint64_t lagrangianIterations = 5000;  ///< its iterations at most
  /// After the Lagrangian bound, CBC solves restricted models (each demand's
  /// `restrictedFlows` flows of least reduced cost, doubled while each is solved) for at
  /// most this share of the time left (0: no), for a better incumbent.
  double restrictedShare = 0.25;
  std::uint64_t restrictedFlows = 4;
  void validate() const;
};

/// @brief The best solution found elsewhere so far (a portfolio's), asked for once the
/// model is built; nullopt when there is none yet.
using IncumbentSource = std::function<std::optional<TeamSolution>()>;

class ExactSolver final : public Solver {
 public:
  explicit ExactSolver(ExactParams params = {});
  [[nodiscard]] std::string_view name() const override { return "exact"; }
  /// @brief Extra start solutions (checked with the validator; invalid ones are ignored).
  void setIncumbentSource(IncumbentSource source) { incumbent_ = std::move(source); }
  /// @brief Throws std::invalid_argument when the start solution is not valid for `problem`,
  /// InputError when its file cannot be read.
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  ExactParams params_;
  IncumbentSource incumbent_;
};

/// @brief A lower bound on the cost of any solution that serves every robot: each robot
/// needs, for each required type, its own instance producing it (sensors not counted).
double completeCostLowerBound(const Problem& problem);

}  // namespace sbcorla
