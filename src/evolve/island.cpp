#include "island.hpp"

#include <algorithm>
#include <atomic>
#include <functional>
#include <numeric>

#include "duplicate_genomes.hpp"
#include "parallel_for.hpp"
#include "sbcorla/evolve/selection.hpp"

namespace sbcorla::detail {

namespace {

constexpr std::uint64_t kBreedStream = 0xB4EEDull << 40;
constexpr std::uint64_t kPruneStream = 0xA17ull << 44;
constexpr std::uint64_t kIslandStream = 0x15A1ull << 48;

}  // namespace

Rng islandRng(std::uint64_t seed, std::uint32_t index) {
  const Rng rng(seed);
  return index == 0 ? rng : rng.split(kIslandStream + index);
}

Island::Island(const ElParams& params, const Problem& problem, const GenomeSpace& space, std::uint32_t index,
               std::size_t workers)
    : params_(params),
      problem_(problem),
      space_(space),
      index_(index),
      workers_(std::max<std::size_t>(1, workers)),
      seedRng_(islandRng(params.seed, index)),
      breed_(seedRng_.split(kBreedStream)) {
  for (std::size_t w = 0; w < workers_; ++w) pruners_.emplace_back(space, problem.team.limits());
}

std::vector<GenerationRecord> Island::takeRecords() {
  std::vector<GenerationRecord> out;
  out.swap(records_);
  return out;
}

bool Island::initialise(const Termination& termination) {
  const auto pop = static_cast<std::size_t>(params_.population);
  population_.assign(pop, Genome{});
  evaluated_.assign(pop, Evaluated{});
  previousEvaluated_.assign(pop, Evaluated{});
  fitnessValues_.assign(pop, 0.0);
  // Each genome from a stream of its own: the same population whatever the threads. At a
  // thousand robots this takes seconds (n(n-1) links per channel), so it polls the
  // termination between genomes and within each.
  const std::function<bool()> stopDrawing = [&] { return termination.shouldStop(0); };
  return parallelFor(
             pop, workers_,
             [&](std::size_t i, std::size_t) {
               Rng r = seedRng_.split(i);
               population_[i] = randomGenome(space_, params_.connectRate, params_.csConnectRate, r, stopDrawing);
             },
             stopDrawing) &&
         !termination.shouldStop(0);
}

void Island::run(int until, const Termination& termination) {
  if (status_ != IslandStatus::Running) return;
  if (!initialised_) {
    initialised_ = true;
    if (!initialise(termination)) {
      status_ = IslandStatus::Stopped;
      stoppedBy_ = termination.check(0).value_or(StopReason::Cancelled);
      return;
    }
  }
  while (true) {
    if (!bred_) breed();
    const int generation = generation_ + 1;
    if (const auto reason = termination.check(static_cast<std::uint64_t>(generation))) {
      status_ = IslandStatus::Stopped;
      stoppedBy_ = *reason;
      return;
    }
    if (!evaluate(generation, termination)) {
      status_ = IslandStatus::Stopped;
      stoppedBy_ = termination.check(static_cast<std::uint64_t>(generation)).value_or(StopReason::Cancelled);
      return;
    }
    generation_ = generation;
    const GenerationRecord& r = records_.back();
    if (r.row.bestFitness > bestFitnessSoFar_ + 1e-12) {
      bestFitnessSoFar_ = r.row.bestFitness;
      sinceImprovement_ = 0;
    } else {
      ++sinceImprovement_;
    }
    complete_ = complete_ || (r.candidate && r.candidate->figures.complete);
    if (params_.stopWhenComplete && complete_)
      status_ = IslandStatus::Complete;
    else if (sinceImprovement_ >= params_.noImprovement)
      status_ = IslandStatus::NoImprovement;
    else if (generation >= params_.generations)
      status_ = IslandStatus::Generations;
    if (status_ != IslandStatus::Running) return;
    bred_ = false;
    if (generation >= until) return;
  }
}

bool Island::evaluate(int generation, const Termination& termination) {
  const ElParams& P = params_;
  const std::size_t pop = population_.size(), n = problem_.team.robotCount();
  const auto stopNow = [&] { return termination.shouldStop(static_cast<std::uint64_t>(generation)); };
  bool complete = true;
  if (P.deleteAlternateWays)
    complete = parallelFor(
        pop, workers_,
        [&](std::size_t i, std::size_t) {
          Rng r = seedRng_.split(kPruneStream + static_cast<std::uint64_t>(generation) * pop + i);
          deleteAlternateWays(space_, population_[i], r);
        },
        stopNow);
  const std::vector<EvaluationSource> sources = findEvaluated(population_, previous_);
  std::vector<std::size_t> fresh;
  for (std::size_t i = 0; i < pop; ++i)
    if (sources[i].kind == EvaluationSource::Kind::Fresh) fresh.push_back(i);
  std::vector<char> evaluatedNow(pop, 0);  // fresh individuals whose evaluation finished (or was cut)
  std::atomic<bool> cut{false};            // a pruning the termination cut short: the generation is over
  complete = complete && parallelFor(
                             fresh.size(), workers_,
                             [&](std::size_t k, std::size_t worker) {
                               Evaluated& e = evaluated_[fresh[k]];
                               e.pruned = pruners_[worker].prune(population_[fresh[k]], stopNow);
                               e.fitness = fitness(P, {e.pruned.figures.cost, e.pruned.complexity(),
                                                       e.pruned.fulfilledTypes, e.pruned.figures.assigned.size(), n});
                               evaluatedNow[fresh[k]] = 1;
                               if (e.pruned.cut) cut.store(true);
                             },
                             stopNow);
  complete = complete && !cut.load();
  GenerationRecord record;
  record.row.generation = generation;
  if (!complete) {
    // A generation cut short still counts what it evaluated (anytime): at a thousand
    // robots the first one can take longer than the whole time limit.
    record.partial = true;
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < pop; ++i) {
      if (!evaluatedNow[i]) continue;
      ++record.evaluations;
      const SolutionFigures& f = evaluated_[i].pruned.figures;
      if (!f.assigned.empty() && (!best || isBetter(f, evaluated_[*best].pruned.figures))) best = i;
    }
    if (best) record.candidate = evaluated_[*best].pruned;
    record.row.elapsedSeconds = termination.elapsed();
    records_.push_back(std::move(record));
    return false;
  }
  record.evaluations = fresh.size();
  for (std::size_t i = 0; i < pop; ++i) {
    if (sources[i].kind == EvaluationSource::Kind::Current) evaluated_[i] = evaluated_[sources[i].index];
    if (sources[i].kind == EvaluationSource::Kind::Previous) evaluated_[i] = previousEvaluated_[sources[i].index];
  }
  // Fittest (first on ties) and best in the order of solutions (first on ties).
  std::size_t fittest = 0, ordered = 0;
  double sum = 0;
  for (std::size_t i = 0; i < pop; ++i) {
    const Evaluated& e = evaluated_[i];
    fitnessValues_[i] = e.fitness.value;
    sum += e.fitness.value;
    if (e.fitness.value > evaluated_[fittest].fitness.value) fittest = i;
    if (isBetter(e.pruned.figures, evaluated_[ordered].pruned.figures)) ordered = i;
    record.maxCost = std::max(record.maxCost, e.pruned.figures.cost);
    record.maxComplexity = std::max(record.maxComplexity, e.pruned.complexity());
    record.maxTypes = std::max(record.maxTypes, e.pruned.fulfilledTypes);
  }
  const Evaluated& best = evaluated_[fittest];
  record.row = {generation,
                best.fitness.value,
                best.pruned.figures.cost,
                best.pruned.complexity(),
                best.pruned.figures.assigned.size(),
                best.pruned.fulfilledTypes,
                sum / static_cast<double>(pop),
                termination.elapsed()};
  record.fittest = best.pruned.solution;
  record.candidate = evaluated_[ordered].pruned;
  records_.push_back(std::move(record));
  return true;
}

std::vector<Migrant> Island::emigrants(std::size_t count) const {
  std::vector<std::size_t> order(population_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  count = std::min(count, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      if (fitnessValues_[a] != fitnessValues_[b]) return fitnessValues_[a] > fitnessValues_[b];
                      return a < b;
                    });
  std::vector<Migrant> out;
  for (std::size_t k = 0; k < count; ++k)
    out.push_back({population_[order[k]], evaluated_[order[k]].pruned, evaluated_[order[k]].fitness});
  return out;
}

void Island::immigrate(const std::vector<Migrant>& migrants) {
  std::vector<std::size_t> order(population_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t count = std::min(migrants.size(), order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      if (fitnessValues_[a] != fitnessValues_[b]) return fitnessValues_[a] < fitnessValues_[b];
                      return a > b;
                    });
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = order[k];
    population_[i] = migrants[k].genome;
    evaluated_[i] = {migrants[k].pruned, migrants[k].fitness};
    fitnessValues_[i] = migrants[k].fitness.value;
  }
}

void Island::breed() {
  const ElParams& P = params_;
  const std::size_t pop = population_.size();
  // The fittest (first on ties) is kept: after immigration it may be a newcomer.
  std::size_t fittest = 0;
  for (std::size_t i = 1; i < pop; ++i)
    if (fitnessValues_[i] > fitnessValues_[fittest]) fittest = i;
  const Selector everyone(fitnessValues_, P.fitnessProportionate, P.tournamentRate);
  const std::vector<std::size_t> pool = everyone.pick(static_cast<std::size_t>(P.selectedCount()), breed_);
  std::vector<double> poolFitness(pool.size());
  for (std::size_t k = 0; k < pool.size(); ++k) poolFitness[k] = fitnessValues_[pool[k]];
  const Selector parents(poolFitness, P.fitnessProportionate, P.tournamentRate);
  std::vector<Genome> next;
  next.reserve(pop);
  next.push_back(population_[fittest]);
  while (next.size() < pop) {
    const Genome& a = population_[pool[parents.pick(breed_)]];
    const Genome& b = population_[pool[parents.pick(breed_)]];
    auto children = breed_.chance(P.crossoverRate) ? crossover(space_, a, b, breed_) : std::pair{a, b};
    for (Genome* child : {&children.first, &children.second}) {
      if (next.size() == pop) break;
      if (breed_.chance(P.mutationRate)) mutate(space_, *child, breed_);
      next.push_back(std::move(*child));
    }
  }
  previous_ = std::move(population_);
  previousEvaluated_.swap(evaluated_);
  population_ = std::move(next);
  bred_ = true;
}

}  // namespace sbcorla::detail
