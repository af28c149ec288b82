#pragma once
// One island of EL (private to src/evolve): a population evolving by Algorithm 3's loop, one
// generation after another, pausing where the islands meet (island_exchange.hpp).

#include <cstdint>
#include <vector>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/evolve/fitness.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/evolve/island_exchange.hpp"
#include "sbcorla/evolve/pruning.hpp"
#include "sbcorla/search/termination.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla::detail {

/// The random streams of island `index`: island 0's are those of the seed itself, so that one
/// island is exactly the EL of one population; island k > 0 gets a stream of its own.
Rng islandRng(std::uint64_t seed, std::uint32_t index);

class Island {
 public:
  /// `params`, `problem` and `space` must outlive the island; `workers` threads evaluate it.
  Island(const ElParams& params, const Problem& problem, const GenomeSpace& space, std::uint32_t index,
         std::size_t workers);

  /// Evolves until generation `until` is evaluated, the island stops itself (-g, -j, a
  /// complete solution) or the termination stops it. It pauses after evaluating, before
  /// breeding the next generation from the evaluated one, so that immigrants arriving in
  /// between are among the parents.
  void run(int until, const Termination& termination);

  [[nodiscard]] std::uint32_t index() const { return index_; }
  [[nodiscard]] IslandStatus status() const { return status_; }
  [[nodiscard]] StopReason stoppedBy() const { return stoppedBy_; }
  /// The records of the generations evaluated since the last call.
  std::vector<GenerationRecord> takeRecords();
  /// Its `count` fittest individuals of the last generation evaluated, fittest first (the
  /// lower index first on ties).
  [[nodiscard]] std::vector<Migrant> emigrants(std::size_t count) const;
  /// `migrants` replace its least fit individuals (the higher index first on ties).
  void immigrate(const std::vector<Migrant>& migrants);

 private:
  struct Evaluated {
    PrunedSolution pruned;
    FitnessValue fitness;
  };
  bool initialise(const Termination& termination);
  /// Evaluates generation `generation`; false when the termination cut it short.
  bool evaluate(int generation, const Termination& termination);
  void breed();

  const ElParams& params_;
  const Problem& problem_;
  const GenomeSpace& space_;
  std::uint32_t index_;
  std::size_t workers_;
  std::vector<Pruner> pruners_;
  Rng seedRng_;
  Rng breed_;
  std::vector<Genome> population_;
  std::vector<Evaluated> evaluated_;
  // The last generation, whose evaluations identical genomes (the elite, parents copied
  // without crossover or mutation) reuse.
  std::vector<Genome> previous_;
  std::vector<Evaluated> previousEvaluated_;
  std::vector<double> fitnessValues_;
  std::vector<GenerationRecord> records_;
  IslandStatus status_ = IslandStatus::Running;
  StopReason stoppedBy_ = StopReason::Completed;
  bool initialised_ = false;
  bool bred_ = true;  // the population is ready to evaluate (false: breed first)
  int generation_ = -1;
  double bestFitnessSoFar_ = -1;
  int sinceImprovement_ = 0;
  bool complete_ = false;  // some generation's best serves every robot
};

}  // namespace sbcorla::detail
