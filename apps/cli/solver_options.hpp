#pragma once
// What `solve` and `learn` share about choosing a solver: `--set KEY=VALUE` turned into the
// solver's parameters, and the progress lines of a search.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/cluster/mpi_world.hpp"
#include "sbcorla/evolve/island_exchange.hpp"
#include "sbcorla/model/team.hpp"
#include "sbcorla/portfolio/registry.hpp"

namespace sbcorla::cli {

/// Adds each `--set KEY=VALUE` to `params` as the parameter's type wants; the error message
/// (naming the setting and the keys the algorithm has) when one is malformed or unknown.
std::optional<std::string> applySettings(const SolverEntry& entry, const std::vector<std::string>& settings,
                                         nlohmann::json& params);

/// "A of N robots assigned, cost C, success probability P".
std::string figuresLine(const Team& team, const SolutionFigures& f);

/// The ranks of the mpirun that started `solve` or `learn`, over which EL's islands spread:
/// without mpirun (MpiWorld::launchedRanks() <= 1) no world and no exchange, MPI untouched.
/// Every rank runs the same command with the same islands; rank 0 (the leader) alone writes
/// and prints.
struct IslandRanks {
  std::unique_ptr<MpiWorld> world;  ///< the process's one world, while the command runs
  std::shared_ptr<IslandExchange> exchange;
  [[nodiscard]] bool leader() const { return !world || world->leader(); }
};
/// Initialises MPI when launched by mpirun with several ranks (std::runtime_error as
/// MpiWorld() throws: a build without MPI started as one of several ranks).
IslandRanks islandRanks();
/// Whether any rank `failed` (collective under mpirun; `failed` alone without it): a rank
/// that could not build its job must not leave the others waiting for it at an exchange.
bool anyRankFailed(const IslandRanks& ranks, bool failed);

/// One stderr line per progress event: "[  1.23 s] source: figures".
ProgressFn progressLines(const Team& team);

}  // namespace sbcorla::cli
