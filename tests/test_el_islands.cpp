// EL on islands: its parameters checked; one island exactly the EL of one population; the
// same seed and K the same run whatever the threads or processes; migration along the ring;
// every answer valid; a stop honoured at once with the best so far.

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "island.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/island_codec.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "support/brute_force.hpp"
#include "support/el_one_population.hpp"
#include "support/fixtures.hpp"
#include "support/random_problem.hpp"
#include "support/stop_at_poll.hpp"

namespace sbcorla {
namespace {

ElParams small(std::uint64_t seed, int islands = 1) {
  ElParams p;
  p.population = 24;
  p.generations = 14;
  p.seed = seed;
  p.islands = islands;
  p.migrationInterval = 3;
  p.migrants = 2;
  return p;
}

std::string rejection(const ElParams& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ElIslands, BadParametersAreRejectedWithTheValue) {
  ElParams p = small(1, 4);
  p.islands = 0;
  EXPECT_EQ(rejection(p), "islands (--islands) must be >= 1, got 0");
  p = small(1, 4);
  p.migrationInterval = 0;
  EXPECT_EQ(rejection(p), "migration interval (--migration-interval) must be >= 1, got 0");
  p = small(1, 4);
  p.migrants = -1;
  EXPECT_EQ(rejection(p), "migrants (--migrants) must be >= 0, got -1");
  p = small(1, 4);
  p.migrants = 24;
  EXPECT_EQ(rejection(p), "migrants (--migrants 24) must be fewer than the population of an island (-p 24)");
  p.islands = 1;  // one island has nobody to send them to
  EXPECT_EQ(rejection(p), "accepted");
  EXPECT_THROW(ElSolver(small(1, 0)), std::invalid_argument);
  EXPECT_EQ(elParamsFromJson({{"islands", 4}, {"migration_interval", 5}, {"migrants", 3}}).migrants, 3);
}

struct ElRun {
  SolveResult result;
  std::vector<GenerationReport> trace;
  std::vector<std::string> warnings;
  std::vector<TeamSolution> hooked;  // the fittest of each generation, as the hook heard it
};

template <class Solver>
ElRun run(Solver& solver, const Problem& p, const Termination& termination = Termination{}) {
  ElRun r;
  solver.setHooks({.warning = [&](const std::string& w) { r.warnings.push_back(w); },
                   .generation = [&](const GenerationReport&, const TeamSolution& s) { r.hooked.push_back(s); }});
  r.result = solver.solve(p, termination);
  r.trace = solver.trace();
  return r;
}

void expectSameTrace(const std::vector<GenerationReport>& a, const std::vector<GenerationReport>& b,
                     const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t g = 0; g < a.size(); ++g) {
    EXPECT_EQ(a[g].generation, b[g].generation) << what;
    EXPECT_EQ(a[g].bestFitness, b[g].bestFitness) << what << " generation " << g;
    EXPECT_EQ(a[g].meanFitness, b[g].meanFitness) << what << " generation " << g;
    EXPECT_EQ(a[g].cost, b[g].cost) << what << " generation " << g;
    EXPECT_EQ(a[g].complexity, b[g].complexity) << what << " generation " << g;
    EXPECT_EQ(a[g].assigned, b[g].assigned) << what << " generation " << g;
    EXPECT_EQ(a[g].fulfilledTypes, b[g].fulfilledTypes) << what << " generation " << g;
  }
}

/// The same run: trace, answer, figures and statistics (times and threads aside).
void expectSameRun(const ElRun& a, const ElRun& b, const std::string& what) {
  expectSameTrace(a.trace, b.trace, what);
  EXPECT_EQ(a.result.solution.nodes, b.result.solution.nodes) << what;
  EXPECT_EQ(a.result.solution.edges, b.result.solution.edges) << what;
  EXPECT_EQ(a.result.figures.assigned, b.result.figures.assigned) << what;
  EXPECT_EQ(a.result.figures.cost, b.result.figures.cost) << what;
  EXPECT_EQ(a.result.status, b.result.status) << what;
  EXPECT_EQ(a.result.stats.stoppedBy, b.result.stats.stoppedBy) << what;
  EXPECT_EQ(a.result.stats.iterations, b.result.stats.iterations) << what;
  EXPECT_EQ(a.result.stats.improvements, b.result.stats.improvements) << what;
  nlohmann::json ea = a.result.stats.extra, eb = b.result.stats.extra;
  for (auto* e : {&ea, &eb}) {
    e->erase("threads");
    e->erase("evaluations");  // the reference does not count them
  }
  EXPECT_EQ(ea, eb) << what;
  EXPECT_EQ(a.warnings, b.warnings) << what;
  ASSERT_EQ(a.hooked.size(), b.hooked.size()) << what;
  for (std::size_t g = 0; g < a.hooked.size(); ++g) EXPECT_EQ(a.hooked[g].edges, b.hooked[g].edges) << what;
}

TEST(ElIslands, OneIslandIsExactlyTheElOfOnePopulation) {
  int runs = 0;
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const Problem p = generateApplication(app, 6 + static_cast<int>(seed), seed);
      ElParams params = small(seed);
      params.deleteAlternateWays = seed == 2;
      params.fitnessProportionate = seed != 3;
      params.stopWhenComplete = seed != 1;
      params.noImprovement = seed == 3 ? 4 : 20;
      params.connectRate = params.csConnectRate = seed == 1 ? 0.8 : 0.4;
      params.maxCost = 20;  // some warnings
      params.threads = static_cast<int>(seed % 2) + 1;
      const std::string what = std::string(applicationInfo(app).letter) + " seed " + std::to_string(seed);
      ElSolver el(params);
      test::OnePopulationEl reference(params);
      expectSameRun(run(el, p), run(reference, p), what);
      ++runs;
    }
  EXPECT_EQ(runs, 12);
}

TEST(ElIslands, OneIslandStoppedAtTheKthPollIsThePopulationStoppedThere) {
  const Problem p = generateApplication(Application::A, 8, 2);
  ElParams params = small(2);
  params.threads = 1;  // the polls in one order
  for (std::uint64_t k : {3u, 40u, 150u, 600u}) {
    const test::PollCounter a(k), b(k);
    Termination ta, tb;
    ta.stopWhen(a.predicate());
    tb.stopWhen(b.predicate());
    ElSolver el(params);
    test::OnePopulationEl reference(params);
    expectSameRun(run(el, p, ta), run(reference, p, tb), "stopped at poll " + std::to_string(k));
  }
}

TEST(ElIslands, SameSeedAndIslandsGiveTheSameRunWithOneTwoOrThreeThreads) {
  for (Application app : {Application::A, Application::C}) {
    const Problem p = generateApplication(app, 8, 5);
    ElParams params = small(5, 4);
    params.stopWhenComplete = false;
    params.deleteAlternateWays = app == Application::C;
    std::optional<ElRun> first;
    for (int threads : {1, 2, 3}) {
      params.threads = threads;
      ElSolver el(params);
      ElRun r = run(el, p);
      EXPECT_EQ(r.result.stats.extra["islands"], 4);
      if (!first)
        first = std::move(r);
      else
        expectSameRun(*first, r, std::string(applicationInfo(app).letter) + " threads " + std::to_string(threads));
    }
    // The evaluations counted are those of the four islands.
    EXPECT_GT(first->result.stats.extra["evaluations"].get<std::uint64_t>(), 4u * 24u);
  }
}

TEST(ElIslands, ADifferentNumberOfIslandsIsADifferentRun) {
  const Problem p = generateApplication(Application::A, 8, 5);
  ElParams params = small(5, 1);
  params.stopWhenComplete = false;
  ElSolver one(params);
  params.islands = 3;
  ElSolver three(params);
  const ElRun a = run(one, p), b = run(three, p);
  bool differ = false;
  for (std::size_t g = 0; g < std::min(a.trace.size(), b.trace.size()); ++g)
    differ = differ || a.trace[g].meanFitness != b.trace[g].meanFitness;
  EXPECT_TRUE(differ);
}

TEST(ElIslands, EveryAnswerAndEveryGenerationsFittestIsValid) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const Problem p = generateApplication(app, 7, seed);
      ElParams params = small(seed, 3);
      params.mutationRate = 0.1;
      params.migrants = static_cast<int>(seed);
      params.connectRate = params.csConnectRate = 0.4;
      ElSolver el(params);
      const ElRun r = run(el, p);
      const std::string what = std::string(applicationInfo(app).letter) + " seed " + std::to_string(seed);
      const ValidationReport report = validate(p, r.result.solution);
      ASSERT_TRUE(report.valid()) << what << "\n" << test::dump(report);
      EXPECT_EQ(report.figures.assigned, r.result.figures.assigned) << what;
      ASSERT_EQ(r.hooked.size(), r.trace.size()) << what;
      for (std::size_t g = 0; g < r.trace.size(); ++g) {
        const ValidationReport fittest = validate(p, r.hooked[g]);
        ASSERT_TRUE(fittest.valid()) << what << " generation " << g;
        EXPECT_EQ(fittest.figures.assigned.size(), r.trace[g].assigned) << what;
        // The answer is the best in the order of solutions over the islands' generations.
        EXPECT_GE(r.result.figures.assigned.size(), r.trace[g].assigned) << what;
      }
    }
}

TEST(ElIslands, NeverBeatTheExhaustiveOptimum) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 60 && compared < 8; ++seed) {
    Rng rng(seed);
    test::RandomProblemOptions o;
    o.maxRobots = 4;
    const Problem p = test::randomProblem(rng, o);
    const test::BruteForceResult best = test::bruteForceOptimum(p, false, 2'000'000);
    if (!best.exhausted || best.figures.assigned.empty()) continue;
    ElSolver el(small(seed, 4));
    const SolveResult r = el.solve(p, Termination{});
    ASSERT_TRUE(validate(p, r.solution).valid());
    EXPECT_FALSE(isBetter(r.figures, best.figures)) << "seed " << seed;
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

TEST(ElIslands, ServeTheDissertationExampleCompletely) {
  const Problem p = test::dissertation();
  ElParams params = small(1, 4);
  params.population = 40;
  ElSolver el(params);
  const SolveResult r = el.solve(p, Termination{});
  EXPECT_TRUE(r.figures.complete);
  EXPECT_EQ(r.stats.extra["stop"], "all robots served");
  EXPECT_TRUE(validate(p, r.solution).valid());
}

TEST(ElIslands, EmigrantsAreTheFittestAndReplaceTheLeastFitOfTheNext) {
  const Problem p = generateApplication(Application::A, 8, 3);
  const GenomeSpace space(p);
  ElParams params = small(3, 2);
  params.connectRate = params.csConnectRate = 0.5;
  detail::Island from(params, p, space, 0, 1), to(params, p, space, 1, 1);
  from.run(0, Termination{});
  to.run(0, Termination{});
  const std::vector<Migrant> leaving = from.emigrants(3);
  ASSERT_EQ(leaving.size(), 3u);
  const std::vector<Migrant> everyone = from.emigrants(24);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(leaving[k].genome, everyone[k].genome);  // the fittest, in order
  for (std::size_t k = 1; k < everyone.size(); ++k) EXPECT_GE(everyone[k - 1].fitness.value, everyone[k].fitness.value);
  const std::vector<Migrant> before = to.emigrants(24);
  to.immigrate(leaving);
  const std::vector<Migrant> after = to.emigrants(24);
  // The newcomers are there, and the three least fit are gone.
  for (const Migrant& m : leaving)
    EXPECT_TRUE(std::any_of(after.begin(), after.end(), [&](const Migrant& a) { return a.genome == m.genome; }));
  for (std::size_t k = 0; k + 3 < before.size(); ++k)
    EXPECT_TRUE(std::any_of(after.begin(), after.end(), [&](const Migrant& a) { return a.genome == before[k].genome; }))
        << k;
  EXPECT_GE(after.back().fitness.value, before.back().fitness.value);
}

/// An exchange that records every report and passes them on.
class RecordingExchange final : public IslandExchange {
 public:
  [[nodiscard]] int processes() const override { return 1; }
  [[nodiscard]] int process() const override { return 0; }
  std::vector<IslandReport> exchange(std::vector<IslandReport> mine) override {
    std::vector<IslandReport> all = local_.exchange(std::move(mine));
    rounds.push_back(all);
    return all;
  }
  std::vector<std::vector<IslandReport>> rounds;

 private:
  LocalIslandExchange local_;
};

TEST(ElIslands, MeetEveryMGenerationsAndTheBestOfAnIslandArrivesInTheNext) {
  const Problem p = generateApplication(Application::B, 8, 4);
  ElParams params = small(4, 3);
  params.stopWhenComplete = false;
  params.noImprovement = 100;
  params.generations = 10;
  auto exchange = std::make_shared<RecordingExchange>();
  ElSolver el(params, exchange);
  const SolveResult r = el.solve(p, Termination{});
  // Meetings after generations 3, 6, 9 and the end at 10.
  ASSERT_EQ(exchange->rounds.size(), 4u);
  for (std::size_t round = 0; round < 3; ++round)
    for (const IslandReport& report : exchange->rounds[round]) {
      EXPECT_EQ(report.records.back().row.generation, static_cast<int>(3 * round + 3));
      ASSERT_EQ(report.emigrants.size(), 2u);
      EXPECT_GE(report.emigrants[0].fitness.value, report.records.back().row.bestFitness);
    }
  // An emigrant is at least as fit as every individual it displaces, so the receiver's
  // fittest at the next meeting is no less fit than the best that arrived (elitism keeps it).
  for (std::size_t round = 0; round + 1 < 3; ++round)
    for (std::uint32_t i = 0; i < 3; ++i) {
      const double arrived = exchange->rounds[round][i].emigrants[0].fitness.value;
      const IslandReport& next = exchange->rounds[round + 1][(i + 1) % 3];
      EXPECT_GE(next.records.front().row.bestFitness, arrived - 1e-12) << "round " << round << " island " << i;
    }
  EXPECT_EQ(r.stats.extra["stop"], "generations");
  EXPECT_EQ(el.trace().size(), 11u);
}

TEST(ElIslands, ReportsSurviveTheirBytes) {
  const Problem p = generateApplication(Application::C, 6, 1);
  auto exchange = std::make_shared<RecordingExchange>();
  ElParams params = small(1, 2);
  params.stopWhenComplete = false;
  ElSolver el(params, exchange);
  el.solve(p, Termination{});
  for (const auto& round : exchange->rounds) {
    const std::string bytes = encodeIslandReports(round);
    EXPECT_EQ(encodeIslandReports(decodeIslandReports(bytes)), bytes);
    EXPECT_THROW(decodeIslandReports(std::string_view(bytes).substr(0, bytes.size() - 1)), std::runtime_error);
  }
  EXPECT_THROW(decodeIslandReports("not a report"), std::runtime_error);
}

/// Processes simulated by threads: an all-gather of the reports' bytes, as the MPI exchange.
class ThreadWorld {
 public:
  explicit ThreadWorld(int size) : size_(size), slots_(static_cast<std::size_t>(size)) {}
  std::vector<std::string> allGather(int rank, std::string mine) {
    std::unique_lock lock(mutex_);
    const std::uint64_t round = round_;
    slots_[static_cast<std::size_t>(rank)] = std::move(mine);
    if (++arrived_ == size_) {
      gathered_ = slots_;
      arrived_ = 0;
      ++round_;
      changed_.notify_all();
    } else {
      changed_.wait(lock, [&] { return round_ != round; });
    }
    return gathered_;
  }
  [[nodiscard]] int size() const { return size_; }

 private:
  int size_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> slots_, gathered_;
  int arrived_ = 0;
  std::uint64_t round_ = 0;
};

class ThreadWorldExchange final : public IslandExchange {
 public:
  ThreadWorldExchange(ThreadWorld& world, int rank) : world_(world), rank_(rank) {}
  [[nodiscard]] int processes() const override { return world_.size(); }
  [[nodiscard]] int process() const override { return rank_; }
  std::vector<IslandReport> exchange(std::vector<IslandReport> mine) override {
    return decodeGatheredReports(world_.allGather(rank_, encodeIslandReports(mine)));
  }

 private:
  ThreadWorld& world_;
  int rank_;
};

TEST(ElIslands, SpreadOverProcessesGiveTheRunOfOneProcess) {
  const Problem p = generateApplication(Application::A, 8, 6);
  ElParams params = small(6, 4);
  params.stopWhenComplete = false;
  params.threads = 1;
  ElSolver alone(params);
  const ElRun expected = run(alone, p);
  for (int processes : {2, 3, 5}) {
    ThreadWorld world(processes);
    std::vector<ElRun> runs(static_cast<std::size_t>(processes));
    std::vector<std::jthread> ranks;
    for (int rank = 0; rank < processes; ++rank)
      ranks.emplace_back([&, rank] {
        ElSolver el(params, std::make_shared<ThreadWorldExchange>(world, rank));
        runs[static_cast<std::size_t>(rank)] = run(el, p);
      });
    ranks.clear();
    for (int rank = 0; rank < processes; ++rank)
      expectSameRun(expected, runs[static_cast<std::size_t>(rank)],
                    std::to_string(processes) + " processes, rank " + std::to_string(rank));
  }
}

TEST(ElIslands, StopPromptlyWhenCancelledWithAValidBestSoFar) {
  const Problem p = generateApplication(Application::B, 30, 2);
  ElParams params;
  params.islands = 4;
  params.population = 60;
  params.generations = 100000;
  params.noImprovement = 100000;
  params.stopWhenComplete = false;
  params.threads = 2;
  for (double limit : {0.0, 0.3}) {
    Termination t;
    t.timeLimit(limit);
    // 100,000 generations: only the limit ends it (a run that missed it would hang the test).
    ElSolver el(params);
    const SolveResult r = el.solve(p, t);
    EXPECT_EQ(r.stats.stoppedBy, StopReason::TimeLimit) << "limit " << limit;
    EXPECT_TRUE(validate(p, r.solution).valid());
    if (limit > 0) {
      EXPECT_FALSE(r.figures.assigned.empty());
    }
  }
  std::atomic<bool> cancel{false};
  Termination t;
  t.cancelOn(&cancel);
  std::jthread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  ElSolver el(params);
  const SolveResult r = el.solve(p, t);
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled);
  EXPECT_TRUE(validate(p, r.solution).valid());
}

}  // namespace
}  // namespace sbcorla
