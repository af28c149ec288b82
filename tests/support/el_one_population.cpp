// EL of one population as it was before islands (the solver's loop at the commit that added
// them, kept verbatim): the reference that `islands` 1 must reproduce bit for bit.
#include "el_one_population.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "duplicate_genomes.hpp"
#include "sbcorla/evolve/fitness.hpp"
#include "sbcorla/evolve/genome.hpp"
#include "sbcorla/evolve/genome_space.hpp"
#include "sbcorla/evolve/pruning.hpp"
#include "sbcorla/evolve/selection.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla::test {

namespace {

constexpr std::uint64_t kBreedStream = 0xB4EEDull << 40;
constexpr std::uint64_t kPruneStream = 0xA17ull << 44;

/// Runs f(index, worker) for index in [0, count) on `workers` threads; stops handing out
/// work once `stop()` is true. Returns false when it stopped early.
template <class F, class Stop>
bool parallelFor(std::size_t count, std::size_t workers, F&& f, Stop&& stop) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> aborted{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto work = [&](std::size_t worker) {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < count;) {
        if (aborted.load() || stop()) {
          aborted.store(true);
          return;
        }
        f(i, worker);
      }
    } catch (...) {
      const std::lock_guard lock(errorMutex);
      if (!error) error = std::current_exception();
      aborted.store(true);
    }
  };
  {
    std::vector<std::jthread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
  }
  if (error) std::rethrow_exception(error);
  return !aborted.load();
}

struct Evaluated {
  PrunedSolution pruned;
  FitnessValue fitness;
};

}  // namespace

SolveResult OnePopulationEl::solve(const Problem& input, const Termination& termination, const ProgressFn& progress) {
  const ElParams& P = params_;
  const Problem problem = withLimits(input, P.maxSubteam, P.maxHelp);
  const std::size_t n = problem.team.robotCount();
  const GenomeSpace space(problem);
  const std::size_t workers = std::max<std::size_t>(
      1, P.threads > 0 ? static_cast<std::size_t>(P.threads) : std::thread::hardware_concurrency());
  std::vector<Pruner> pruners;
  for (std::size_t w = 0; w < workers; ++w) pruners.emplace_back(space, problem.team.limits());
  const auto warn = [&](const std::string& message) {
    if (hooks_.warning) hooks_.warning(message);
  };
  for (const Sensor& s : problem.team.sensors())
    if (s.cost > P.maxSensorCost)
      warn(fmt::format("sensor '{}' costs {}, more than MAX_SENSOR_COST (-e {})", s.name, s.cost, P.maxSensorCost));

  Incumbent incumbent(problem, termination, progress);
  trace_.clear();
  const Rng seedRng(P.seed);
  Rng breed = seedRng.split(kBreedStream);
  const auto pop = static_cast<std::size_t>(P.population);
  std::vector<Genome> population(pop);
  // Each genome from a stream of its own: the same population whatever the threads. At a
  // thousand robots this takes seconds (n(n-1) links per channel), so it polls the
  // termination between genomes.
  const bool populated = parallelFor(
      pop, workers,
      [&](std::size_t i, std::size_t) {
        Rng r = seedRng.split(i);
        population[i] = randomGenome(space, P.connectRate, P.csConnectRate, r);
      },
      [&] { return termination.shouldStop(0); });

  std::vector<Evaluated> evaluated(pop);
  // The last generation, whose evaluations identical genomes (the elite, parents copied
  // without crossover or mutation) reuse.
  std::vector<Genome> previous;
  std::vector<Evaluated> previousEvaluated(pop);
  std::vector<double> fitnessValues(pop);
  bool warnedCost = false, warnedComplexity = false, warnedTypes = false;
  double bestFitnessSoFar = -1;
  int sinceImprovement = 0;
  std::uint64_t fitterGenerations = 0;
  // "stop" refines stopped_by for a run that ended by itself; a termination spells it as
  // stopped_by does (time_limit, cancelled, ...).
  StopReason stoppedBy = populated ? StopReason::Completed : termination.check(0).value_or(StopReason::Cancelled);
  std::string stop = populated ? "generations" : std::string(stopReasonName(stoppedBy));
  int generation = 0;

  for (; populated; ++generation) {
    if (const auto reason = termination.check(static_cast<std::uint64_t>(generation))) {
      stoppedBy = *reason;
      stop = stopReasonName(stoppedBy);
      break;
    }
    const auto stopNow = [&] { return termination.shouldStop(static_cast<std::uint64_t>(generation)); };
    bool complete = true;
    if (P.deleteAlternateWays)
      complete = parallelFor(
          pop, workers,
          [&](std::size_t i, std::size_t) {
            Rng r = seedRng.split(kPruneStream + static_cast<std::uint64_t>(generation) * pop + i);
            deleteAlternateWays(space, population[i], r);
          },
          stopNow);
    const std::vector<sbcorla::detail::EvaluationSource> sources = sbcorla::detail::findEvaluated(population, previous);
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < pop; ++i)
      if (sources[i].kind == sbcorla::detail::EvaluationSource::Kind::Fresh) fresh.push_back(i);
    std::vector<char> evaluatedNow(pop, 0);  // fresh individuals whose evaluation finished (or was cut)
    std::atomic<bool> cut{false};            // a pruning the termination cut short: the generation is over
    complete = complete && parallelFor(
                               fresh.size(), workers,
                               [&](std::size_t k, std::size_t worker) {
                                 Evaluated& e = evaluated[fresh[k]];
                                 e.pruned = pruners[worker].prune(population[fresh[k]], stopNow);
                                 e.fitness = fitness(P, {e.pruned.figures.cost, e.pruned.complexity(),
                                                         e.pruned.fulfilledTypes, e.pruned.figures.assigned.size(), n});
                                 evaluatedNow[fresh[k]] = 1;
                                 if (e.pruned.cut) cut.store(true);
                               },
                               stopNow);
    complete = complete && !cut.load();
    for (std::size_t i = 0; complete && i < pop; ++i) {
      if (sources[i].kind == sbcorla::detail::EvaluationSource::Kind::Current)
        evaluated[i] = evaluated[sources[i].index];
      if (sources[i].kind == sbcorla::detail::EvaluationSource::Kind::Previous)
        evaluated[i] = previousEvaluated[sources[i].index];
    }
    if (!complete) {
      // A generation cut short still counts what it evaluated (anytime): at a thousand
      // robots the first one can take longer than the whole time limit.
      for (std::size_t i = 0; i < pop; ++i)
        if (evaluatedNow[i]) incumbent.offer(evaluated[i].pruned.solution, evaluated[i].pruned.figures);
      stoppedBy = termination.check(static_cast<std::uint64_t>(generation)).value_or(StopReason::Cancelled);
      stop = stopReasonName(stoppedBy);
      break;
    }

    // Fittest (first on ties) and best in the order of solutions (first on ties).
    std::size_t fittest = 0, ordered = 0;
    double sum = 0, maxCost = 0;
    std::size_t maxComplexity = 0, maxTypes = 0;
    for (std::size_t i = 0; i < pop; ++i) {
      const Evaluated& e = evaluated[i];
      fitnessValues[i] = e.fitness.value;
      sum += e.fitness.value;
      if (e.fitness.value > evaluated[fittest].fitness.value) fittest = i;
      if (isBetter(e.pruned.figures, evaluated[ordered].pruned.figures)) ordered = i;
      maxCost = std::max(maxCost, e.pruned.figures.cost);
      maxComplexity = std::max(maxComplexity, e.pruned.complexity());
      maxTypes = std::max(maxTypes, e.pruned.fulfilledTypes);
    }
    if (!warnedCost && maxCost > P.maxCost) {
      warnedCost = true;
      warn(fmt::format("generation {}: a pruned individual costs {}, more than MAX_COST (-d {}); its cost term is 0",
                       generation, maxCost, P.maxCost));
    }
    if (!warnedComplexity && static_cast<double>(maxComplexity) > P.maxComplexity) {
      warnedComplexity = true;
      warn(
          fmt::format("generation {}: a pruned individual has {} edges, more than MAX_COMPLEXITY (-y {}); its "
                      "complexity term is 0",
                      generation, maxComplexity, P.maxComplexity));
    }
    if (!warnedTypes && static_cast<double>(maxTypes) > P.maxTypes) {
      warnedTypes = true;
      warn(
          fmt::format("generation {}: a pruned individual delivers {} required types, more than MAX_UTILITY (-t {}); "
                      "its fulfilled-types term is 1",
                      generation, maxTypes, P.maxTypes));
    }

    const double elapsed = termination.elapsed();
    const Evaluated& best = evaluated[fittest];
    trace_.push_back({generation, best.fitness.value, best.pruned.figures.cost, best.pruned.complexity(),
                      best.pruned.figures.assigned.size(), best.pruned.fulfilledTypes, sum / static_cast<double>(pop),
                      elapsed});
    if (hooks_.generation) hooks_.generation(trace_.back(), best.pruned.solution);

    const bool improvedFitness = best.fitness.value > bestFitnessSoFar + 1e-12;
    if (improvedFitness) {
      bestFitnessSoFar = best.fitness.value;
      sinceImprovement = 0;
      ++fitterGenerations;
    } else {
      ++sinceImprovement;
    }
    const Evaluated& candidate = evaluated[ordered];
    incumbent.setIterations(static_cast<std::uint64_t>(generation));
    if (!incumbent.offer(candidate.pruned.solution, candidate.pruned.figures, elapsed)) incumbent.report(false);

    if (P.stopWhenComplete && incumbent.figures().complete) {
      stop = "all robots served";
      break;
    }
    if (sinceImprovement >= P.noImprovement) {
      stop = "no improvement";
      break;
    }
    if (generation >= P.generations) break;

    // Breed the next generation from the un-pruned population.
    const Selector everyone(fitnessValues, P.fitnessProportionate, P.tournamentRate);
    const std::vector<std::size_t> pool = everyone.pick(static_cast<std::size_t>(P.selectedCount()), breed);
    std::vector<double> poolFitness(pool.size());
    for (std::size_t k = 0; k < pool.size(); ++k) poolFitness[k] = fitnessValues[pool[k]];
    const Selector parents(poolFitness, P.fitnessProportionate, P.tournamentRate);
    std::vector<Genome> next;
    next.reserve(pop);
    next.push_back(population[fittest]);
    while (next.size() < pop) {
      const Genome& a = population[pool[parents.pick(breed)]];
      const Genome& b = population[pool[parents.pick(breed)]];
      auto children = breed.chance(P.crossoverRate) ? crossover(space, a, b, breed) : std::pair{a, b};
      for (Genome* child : {&children.first, &children.second}) {
        if (next.size() == pop) break;
        if (breed.chance(P.mutationRate)) mutate(space, *child, breed);
        next.push_back(std::move(*child));
      }
    }
    previous = std::move(population);
    previousEvaluated.swap(evaluated);
    population = std::move(next);
  }

  incumbent.setIterations(static_cast<std::uint64_t>(trace_.size()));
  SolveResult result = incumbent.result(SolveStatus::Timeout, stoppedBy);
  // EL counts an improvement when the fittest pruned individual got fitter.
  result.stats.improvements = fitterGenerations;
  result.stats.extra = {{"generations", trace_.empty() ? 0 : trace_.back().generation},
                        {"stop", stop},
                        {"best_fitness", trace_.empty() ? 0.0 : bestFitnessSoFar},
                        {"population", P.population},
                        {"seed", P.seed},
                        {"threads", workers},
                        {"genome_nodes", space.nodeCount()},
                        {"genome_connections", space.connectionCount()}};
  result.stats.evolution =
      EvolutionFigures{trace_.empty() ? 0 : trace_.back().generation, stop, trace_.empty() ? 0.0 : bestFitnessSoFar};
  return result;
}

}  // namespace sbcorla::test
