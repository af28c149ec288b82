#include "sbcorla/evolve/el_solver.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "island.hpp"
#include "island_ring.hpp"
#include "parallel_for.hpp"
#include "sbcorla/evolve/el_estimate.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/search/incumbent.hpp"

namespace sbcorla {

std::size_t schemaNodeCount(const Problem& problem) {
  // Counted, not built: the space holds n(n-1) links per channel (minutes at 10,000 robots).
  const Team& team = problem.team;
  std::size_t nodes = 0;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (SchemaId s : team.schemasOf(r)) nodes += team.schema(s).isCommunication() ? 2 : 1;
  return nodes;
}

std::string ElSolver::summary(const SolveResult& r) const {
  const EvolutionFigures e = r.stats.evolution.value_or(EvolutionFigures{0, "?", 0.0});
  return fmt::format("first solution {}, {} generations in {:.3f} s (stopped: {}), best fitness {:.4f}",
                     firstSolutionText(r.stats), e.generations, r.stats.elapsedSeconds, e.stop, e.bestFitness);
}

namespace {

/// Folds the islands' records into the run's trace, warnings, hooks and incumbent, one
/// generation at a time and the islands in order within it: every process folds the same
/// reports alike. With one island each trace row is that island's, exactly.
class RunRecord {
 public:
  RunRecord(const ElParams& params, const SearchHooks& hooks, Incumbent& incumbent, std::vector<ElGeneration>& trace)
      : params_(params), hooks_(hooks), incumbent_(incumbent), trace_(trace) {}

  void add(const std::vector<IslandReport>& reports) {
    int first = std::numeric_limits<int>::max(), last = -1;
    for (const IslandReport& r : reports)
      for (const GenerationRecord& g : r.records) {
        first = std::min(first, g.row.generation);
        last = std::max(last, g.row.generation);
      }
    for (int generation = first; generation <= last; ++generation) {
      std::vector<const GenerationRecord*> here;  // in island order
      for (const IslandReport& r : reports)
        for (const GenerationRecord& g : r.records)
          if (g.row.generation == generation) here.push_back(&g);
      addGeneration(generation, here);
    }
  }

  [[nodiscard]] std::uint64_t fitterGenerations() const { return fitterGenerations_; }
  [[nodiscard]] double bestFitness() const { return bestFitnessSoFar_; }
  [[nodiscard]] std::uint64_t evaluations() const { return evaluations_; }

 private:
  void warn(const std::string& message) const {
    if (hooks_.warning) hooks_.warning(message);
  }

  void addGeneration(int generation, const std::vector<const GenerationRecord*>& here) {
    const GenerationRecord* fittest = nullptr;
    double meanSum = 0, elapsed = 0, maxCost = 0;
    std::size_t full = 0, maxComplexity = 0, maxTypes = 0;
    for (const GenerationRecord* g : here) {
      evaluations_ += g->evaluations;
      if (g->partial) continue;
      ++full;
      if (!fittest || g->row.bestFitness > fittest->row.bestFitness) fittest = g;
      meanSum += g->row.meanFitness;
      elapsed = std::max(elapsed, g->row.elapsedSeconds);
      maxCost = std::max(maxCost, g->maxCost);
      maxComplexity = std::max(maxComplexity, g->maxComplexity);
      maxTypes = std::max(maxTypes, g->maxTypes);
    }
    if (fittest) {
      const ElParams& P = params_;
      if (!warnedCost_ && maxCost > P.maxCost) {
        warnedCost_ = true;
        warn(fmt::format("generation {}: a pruned individual costs {}, more than MAX_COST (-d {}); its cost term is 0",
                         generation, maxCost, P.maxCost));
      }
      if (!warnedComplexity_ && static_cast<double>(maxComplexity) > P.maxComplexity) {
        warnedComplexity_ = true;
        warn(
            fmt::format("generation {}: a pruned individual has {} edges, more than MAX_COMPLEXITY (-y {}); its "
                        "complexity term is 0",
                        generation, maxComplexity, P.maxComplexity));
      }
      if (!warnedTypes_ && static_cast<double>(maxTypes) > P.maxTypes) {
        warnedTypes_ = true;
        warn(fmt::format(
            "generation {}: a pruned individual delivers {} required types, more than MAX_UTILITY (-t {}); its "
            "fulfilled-types term is 1",
            generation, maxTypes, P.maxTypes));
      }
      ElGeneration row = fittest->row;
      row.meanFitness = full == 1 ? fittest->row.meanFitness : meanSum / static_cast<double>(full);
      row.elapsedSeconds = elapsed;  // when the last island finished it
      trace_.push_back(row);
      if (hooks_.generation) hooks_.generation(trace_.back(), fittest->fittest);
      if (row.bestFitness > bestFitnessSoFar_ + 1e-12) {
        bestFitnessSoFar_ = row.bestFitness;
        ++fitterGenerations_;
      }
      incumbent_.setIterations(static_cast<std::uint64_t>(generation));
    }
    bool taken = false;
    for (const GenerationRecord* g : here) {
      if (!g->candidate) continue;
      // A generation cut short offers what it evaluated (anytime), found now.
      const std::optional<double> found = g->partial ? std::nullopt : std::optional(g->row.elapsedSeconds);
      taken = incumbent_.offer(g->candidate->solution, g->candidate->figures, found) || taken;
    }
    if (fittest && !taken) incumbent_.report(false);
  }

  const ElParams& params_;
  const SearchHooks& hooks_;
  Incumbent& incumbent_;
  std::vector<ElGeneration>& trace_;
  bool warnedCost_ = false, warnedComplexity_ = false, warnedTypes_ = false;
  double bestFitnessSoFar_ = -1;
  std::uint64_t fitterGenerations_ = 0;
  std::uint64_t evaluations_ = 0;
};

}  // namespace

ElSolver::ElSolver(ElParams params, std::shared_ptr<IslandExchange> exchange)
    : params_(params), exchange_(std::move(exchange)) {
  params_.validate();
}

std::size_t ElSolver::threads() const {
  return std::max<std::size_t>(
      1, params_.threads > 0 ? static_cast<std::size_t>(params_.threads) : std::thread::hardware_concurrency());
}

std::optional<std::string> ElSolver::cannotFit(const Problem& input, const ResourceBudget& budget) const {
  const Problem problem = withLimits(input, params_.maxSubteam, params_.maxHelp);
  const auto individuals = static_cast<std::size_t>(params_.population) * params_.islands;
  if (auto why = elMisfit(estimateEl(problem, threads()), individuals, budget)) return "el: " + *why;
  return std::nullopt;
}

SolveResult ElSolver::solve(const Problem& input, const Termination& termination, const ProgressFn& progress) {
  ElParams P = params_;
  const Problem problem = withLimits(input, P.maxSubteam, P.maxHelp);
  trace_.clear();
  // The estimate before anything is built: a population that cannot fit the memory left,
  // or whose first generation cannot end in half the time left (the generations after it
  // are where EL improves), shrinks to what fits; a space that leaves room for no two
  // individuals per island is not built at all.
  const ElEstimate estimate = estimateEl(problem, threads());
  const ResourceBudget budget = budgetOf(termination);
  constexpr double kFirstGenerationShare = 0.5;
  ResourceBudget firstGeneration = budget;
  if (firstGeneration.seconds) *firstGeneration.seconds *= kFirstGenerationShare;
  std::string limitedBy;
  const auto islandCount = static_cast<std::size_t>(P.islands);
  const std::size_t individuals = static_cast<std::size_t>(P.population) * islandCount;
  if (const auto why = elMisfit(estimate, individuals, firstGeneration)) {
    constexpr std::size_t kFewest = 2;
    const std::size_t fit = std::max(estimate.fittingPopulation(individuals, firstGeneration),
                                     std::min(estimate.fittingPopulation(individuals, budget), kFewest * islandCount)) /
                            islandCount;
    if (fit < kFewest) {
      Incumbent none(problem, termination, progress);
      // A limit already reached is what stopped it, and it is also why nothing fits.
      SolveResult skipped = none.result(SolveStatus::Timeout, termination.check(0).value_or(StopReason::Completed));
      skipped.stats.skipped.push_back("el: " + *why + "; not even two individuals per island fit");
      skipped.stats.extra = {{"generations", 0},
                             {"stop", "skipped"},
                             {"population", 0},
                             {"seed", P.seed},
                             {"genome_connections", estimate.connections}};
      skipped.stats.evolution = EvolutionFigures{0, "skipped", 0.0};
      return skipped;
    }
    limitedBy = fmt::format("population {} instead of {}: {}", fit, P.population, *why);
    if (hooks_.warning) hooks_.warning("el: " + limitedBy);
    P.population = static_cast<int>(fit);
  }
  const GenomeSpace space(problem);
  for (const Sensor& s : problem.team.sensors())
    if (s.cost > P.maxSensorCost && hooks_.warning)
      hooks_.warning(
          fmt::format("sensor '{}' costs {}, more than MAX_SENSOR_COST (-e {})", s.name, s.cost, P.maxSensorCost));

  Incumbent incumbent(problem, termination, progress);
  LocalIslandExchange local;
  IslandExchange& exchange = exchange_ ? *exchange_ : local;
  const std::vector<std::uint32_t> owned = ownedIslands(P.islands, exchange.processes(), exchange.process());
  // The islands run on min(threads, islands) threads, and each evaluates its population on
  // its share of the threads: never more than `threads` in all.
  const std::size_t threadCount = threads();
  const std::size_t pool = std::clamp<std::size_t>(owned.size(), 1, threadCount);
  const std::size_t workers = std::max<std::size_t>(1, threadCount / pool);
  std::vector<std::unique_ptr<detail::Island>> islands;
  for (std::uint32_t i : owned) islands.push_back(std::make_unique<detail::Island>(P, problem, space, i, workers));

  // One island is folded in after every generation, as it evolves (progress as it comes);
  // several meet every M generations, where the emigrants leave.
  const int interval = P.islands == 1 ? 1 : P.migrationInterval;
  const bool migrate = P.islands > 1 && P.migrants > 0;
  RunRecord record(P, hooks_, incumbent, trace_);
  detail::IslandVerdict verdict;
  for (int until = P.islands == 1 ? 0 : interval;; until += interval) {
    std::vector<detail::Island*> live;
    for (const auto& island : islands)
      if (island->status() == IslandStatus::Running) live.push_back(island.get());
    detail::parallelFor(
        live.size(), std::min(pool, live.size()), [&](std::size_t k, std::size_t) { live[k]->run(until, termination); },
        [] { return false; });
    std::vector<IslandReport> mine;
    for (const auto& island : islands) {
      IslandReport r{island->index(), island->status(), island->stoppedBy(), island->takeRecords(), {}};
      if (migrate && r.status == IslandStatus::Running)
        r.emigrants = island->emigrants(static_cast<std::size_t>(P.migrants));
      mine.push_back(std::move(r));
    }
    // The main thread meets the other processes (an MPI exchange must be called from it).
    const std::vector<IslandReport> all = exchange.exchange(std::move(mine));
    detail::checkReports(all, P.islands);
    record.add(all);
    verdict = detail::decide(all);
    if (verdict.stop) break;
    for (const IslandReport& r : all) {
      const std::uint32_t to = detail::ringSuccessor(r.island, P.islands);
      for (const auto& island : islands)
        if (!r.emigrants.empty() && island->index() == to && island->status() == IslandStatus::Running)
          island->immigrate(r.emigrants);
    }
  }

  incumbent.setIterations(static_cast<std::uint64_t>(trace_.size()));
  SolveResult result = incumbent.result(SolveStatus::Timeout, verdict.stoppedBy);
  // EL counts an improvement when the fittest pruned individual got fitter.
  result.stats.improvements = record.fitterGenerations();
  const int generations = trace_.empty() ? 0 : trace_.back().generation;
  const double bestFitness = trace_.empty() ? 0.0 : record.bestFitness();
  result.stats.extra = {{"generations", generations},
                        {"stop", verdict.why},
                        {"best_fitness", bestFitness},
                        {"population", P.population},
                        {"seed", P.seed},
                        {"threads", pool * workers},
                        {"genome_nodes", space.nodeCount()},
                        {"genome_connections", space.connectionCount()},
                        {"evaluations", record.evaluations()}};
  if (!limitedBy.empty()) result.stats.extra["population_limited"] = limitedBy;
  if (P.islands > 1) {
    result.stats.extra["islands"] = P.islands;
    result.stats.extra["migration_interval"] = P.migrationInterval;
    result.stats.extra["migrants"] = P.migrants;
  }
  result.stats.evolution = EvolutionFigures{generations, verdict.why, bestFitness};
  return result;
}

}  // namespace sbcorla
