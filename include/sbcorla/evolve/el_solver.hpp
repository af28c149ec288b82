#pragma once
/// @file el_solver.hpp
/// @brief EL, the evolutionary search of Algorithm 3: a genetic algorithm over
/// schema-connection graphs whose pruned individuals are valid team solutions.
///
/// Each generation: the un-pruned population is evaluated (every individual pruned, its
/// fitness that of its pruned solution, spec section 6); the fittest is kept unchanged
/// (elitism of one); ξ individuals are selected (fitness-proportionate or tournament);
/// pairs drawn from them by the same method are crossed at rate γ (Figure 4.1) and each
/// child mutated at rate δ. The search stops when a pruned individual serves every
/// robot, after `-j` generations without a fitter pruned best, after `-g` generations, or
/// when the termination says so. It returns the best pruned solution in the order of
/// solutions (spec section 3) among all evaluated, and the per-generation trace.
///
/// Randomness: initialisation draws individual i from stream i of the seed, breeding uses
/// its own stream, and delete_alternate_ways draws per (generation, individual); results
/// are gathered by index, so the thread count never changes the outcome.
///
/// Islands (`islands` K > 1): K populations of `population` individuals each evolve as
/// above, island k from streams of its own (island 0's are the seed's), and meet every
/// `migration_interval` generations (island_exchange.hpp): each sends its `migrants` fittest
/// to the next island of the ring, where they replace the least fit before the next
/// generation is bred. An island stops itself as one population would (-g, -j, a complete
/// solution); the run stops at a meeting where an island served every robot, where every
/// island stopped, or where the termination stopped one. The trace's row of a generation is
/// the fittest over the islands, its mean the mean over them; the answer is the best in the
/// order of solutions over all islands (the lower island first on ties). Islands run on
/// min(threads, K) threads, or spread over processes by an IslandExchange (MPI ranks); the
/// result depends on the seed and K only. K = 1 is exactly the EL of one population.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/evolve/island_exchange.hpp"
#include "sbcorla/search/solver.hpp"

namespace sbcorla {

/// @brief One row of the trace: the fittest pruned individual of a generation.
using ElGeneration = GenerationReport;

/// @brief The EL search. Parameters are validated at construction (std::invalid_argument).
class ElSolver final : public Solver {
 public:
  /// @brief `exchange` spreads the islands over processes (every process builds the solver
  /// alike and calls solve() with the same problem); null: this process runs them all.
  explicit ElSolver(ElParams params, std::shared_ptr<IslandExchange> exchange = nullptr);

  [[nodiscard]] std::string_view name() const override { return "el"; }
  [[nodiscard]] std::string summary(const SolveResult& result) const override;
  [[nodiscard]] const ElParams& params() const { return params_; }

  /// @brief `generation` is called after every generation (including the initial
  /// population) with its trace row and the fittest pruned individual's solution; `warning`
  /// receives warnings: a normalising maximum (-d, -y, -t) exceeded, once each per run, with
  /// the largest value seen in that generation; a sensor dearer than -e.
  void setHooks(SearchHooks hooks) override { hooks_ = std::move(hooks); }

  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress = {}) override;
  /// @brief Whether the genome space and a first generation of the whole population fit
  /// `budget` (el_estimate.hpp). Run alone, EL instead shrinks its population to what fits,
  /// and is skipped only when not even two individuals do.
  [[nodiscard]] std::optional<std::string> cannotFit(const Problem& problem,
                                                     const ResourceBudget& budget) const override;

  /// @brief The trace of the last solve, one row per generation.
  [[nodiscard]] const std::vector<ElGeneration>& trace() const { return trace_; }

 private:
  [[nodiscard]] std::size_t threads() const;
  ElParams params_;
  std::shared_ptr<IslandExchange> exchange_;
  SearchHooks hooks_;
  std::vector<ElGeneration> trace_;
};

/// @brief The number of schema nodes of the EL graph for a problem (`-f`, NEED_SUM_SCHEMA):
/// one per robot and schema, two per communication schema (send and receive).
std::size_t schemaNodeCount(const Problem& problem);

}  // namespace sbcorla
