#pragma once
/// @file sensor_search.hpp
/// @brief Sensor-set local search, in the manner of facility location's add/drop/swap
/// search: which sensors a solution turns on (each paid once per robot, shared by every
/// schema that needs it) decides much of its cost, and a greedy search that may use only
/// those sensors finds how to share them. On application A the best solutions known make
/// a few camera robots "hubs" that localise from a gps partner and then localise three
/// others; CA over every ordering misses them (67 at 15 robots, where 63.5 exists), but
/// CA on the team with only the hubs' cameras finds them in its first ordering.
///
/// The search starts from the sensors of a solution (a given start, or CA's on the whole
/// team), and tries neighbouring sensor sets in turn: one sensor dropped; one swapped for
/// an unused sensor of the same kind on another robot; one added. Each set is judged by
/// CA and RA on the team restricted to it (their solutions are solutions of the whole
/// team); the first better one (spec's order of solutions) is taken, and the search goes
/// on from the sensors it uses, until no neighbour is better. From such a local optimum a
/// kick (two to four random sensors of the best solution's set switched on or off) starts
/// the next descent, until `patience` kicks in a row found nothing better. This runs
/// twice: first with the private sensors (whose schemas are all about their own robot,
/// like A's gps) always on, so that only sensors serving others move, then over every
/// sensor with a cost from the best found. It ends there or when the termination fires.
/// Deterministic for a seed (nothing depends on time or threads, unless the termination
/// cuts it short).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/search/potential_solution.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/util/param_table.hpp"

namespace sbcorla {

/// @brief Parameters of the sensor-set local search.
struct SensorSearchParams {
  std::uint64_t caTrials = 50;        ///< CA orderings per sensor set (0: none)
  std::uint64_t raTrials = 50;        ///< RA random orderings per sensor set (0: none)
  std::uint64_t seed = 1;             ///< RA's seeds, the order neighbours are tried in, the kicks
  std::uint64_t patience = 20;        ///< kicks in a row without a better solution before it ends
  std::optional<TeamSolution> start;  ///< a valid solution whose sensors the search starts from
  std::string startFile;              ///< or a solution file to read it from (when `start` is empty)
  PotentialOptions potential;
  /// @brief Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// @brief The parameter table of the sensor search.
const ParamTable<SensorSearchParams>& sensorSearchParamTable();

/// @brief The sensor-set local search (`--algo sensors`); `iterations` counts the sensor
/// sets judged.
class SensorSearchSolver final : public Solver {
 public:
  explicit SensorSearchSolver(SensorSearchParams params = {});
  [[nodiscard]] std::string_view name() const override { return "sensors"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;

 private:
  SensorSearchParams params_;
};

/// @brief `problem` with robot r carrying only `sensors[r]` (a subset of its own). Every
/// id (sensor, type, schema, robot) is kept, so a solution of the result is a solution
/// of `problem`. Throws std::invalid_argument for a wrong count or a sensor r lacks.
Problem withSensors(const Problem& problem, const std::vector<std::vector<SensorId>>& sensors);

}  // namespace sbcorla
