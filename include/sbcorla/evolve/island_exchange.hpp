#pragma once
/// @file island_exchange.hpp
/// @brief EL on islands: what an island tells the others at a synchronisation point, and the
/// exchange that carries it between the processes that own islands.
///
/// K islands evolve independently between synchronisation points, which come every M
/// generations (ElParams::migrationInterval). At each one, every process hands the exchange
/// the reports of the islands it owns (island i lives on process i mod P) and gets every
/// island's report back, in island order, on every process. Each process then decides the
/// same thing from the same reports: whether the run stops, which emigrants go where
/// (island i's to island (i+1) mod K), the trace and the best solution. The exchange is thus
/// the only point where processes meet, and the outcome depends on the seed and K alone.
///
/// The evolve layer knows no MPI: the in-process exchange is below, the MPI one is in the
/// cluster layer (cluster/mpi_island_exchange.hpp), and both move the same bytes
/// (island_codec.hpp).

#include <cstdint>
#include <optional>
#include <vector>

#include "sbcorla/evolve/fitness.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/pruning.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief Where an island stands at a synchronisation point.
enum class IslandStatus : std::uint8_t {
  Running,        ///< evolved to the synchronisation point and goes on
  Complete,       ///< stopped itself: a pruned individual serves every robot (stop_when_complete)
  NoImprovement,  ///< stopped itself: -j generations without a fitter individual
  Generations,    ///< stopped itself: -g generations
  Stopped,        ///< the termination stopped it (time limit, cancellation): not deterministic
};

/// @brief One generation of one island, as the trace, the hooks and the incumbent need it.
struct GenerationRecord {
  GenerationReport row;  ///< its fittest pruned individual and the population's mean fitness
  TeamSolution fittest;  ///< that individual's solution (SearchHooks::generation)
  /// The best of the generation in the order of solutions (offered to the incumbent); with
  /// `partial`, the best of those evaluated before the stop; absent when there was none.
  std::optional<PrunedSolution> candidate;
  double maxCost = 0;  ///< the largest of the generation, for the warnings of -d, -y, -t
  std::size_t maxComplexity = 0, maxTypes = 0;
  std::uint64_t evaluations = 0;  ///< individuals pruned (not copied from identical ones)
  bool partial = false;           ///< cut short by the termination: only `candidate` and `evaluations` hold
};

/// @brief An individual sent to another island, with its evaluation (pruning is a function of
/// the genome, so the receiver need not prune it again).
struct Migrant {
  Genome genome;
  PrunedSolution pruned;
  FitnessValue fitness;
};

/// @brief What one island tells the others at a synchronisation point.
struct IslandReport {
  std::uint32_t island = 0;
  IslandStatus status = IslandStatus::Running;
  StopReason stoppedBy = StopReason::Completed;  ///< with IslandStatus::Stopped
  /// Its generations since the last synchronisation point, in order (the last may be partial).
  std::vector<GenerationRecord> records;
  /// Its fittest individuals after the generation of this point, fittest first (Running only).
  std::vector<Migrant> emigrants;
};

/// @brief The processes that share a run's islands. Every call is collective: each process
/// makes the same calls in the same order, from the thread that created the exchange.
class IslandExchange {
 public:
  virtual ~IslandExchange() = default;
  /// @brief How many processes own islands (P), and which this one is (in [0, P)).
  [[nodiscard]] virtual int processes() const = 0;
  [[nodiscard]] virtual int process() const = 0;
  /// @brief This process's island reports in (any order), every process's out, in island order.
  virtual std::vector<IslandReport> exchange(std::vector<IslandReport> mine) = 0;
};

/// @brief One process owns every island: the exchange hands the reports back.
class LocalIslandExchange final : public IslandExchange {
 public:
  [[nodiscard]] int processes() const override { return 1; }
  [[nodiscard]] int process() const override { return 0; }
  std::vector<IslandReport> exchange(std::vector<IslandReport> mine) override;
};

/// @brief The islands process `process` of `processes` owns: i with i mod processes == process.
std::vector<std::uint32_t> ownedIslands(int islands, int processes, int process);

}  // namespace sbcorla
