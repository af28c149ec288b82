// EL (Algorithm 3) as a solver: parameters rejected, same seed same trace whatever the
// thread count, every generation's pruned best valid, complete solutions where the
// dissertation expects them, never better than the exhaustive optimum; and the CLI.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "support/brute_force.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"
#include "support/stop_at_poll.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using test::dump;

ElParams small(std::uint64_t seed = 1) {
  ElParams p;
  p.population = 60;
  p.generations = 12;
  p.seed = seed;
  return p;
}

TEST(ElSolver, BadParametersAreRejectedWithTheValue) {
  try {
    makeSolver("el", {{"mutation_rate", 1.3}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mutation rate (-m) must be in [0, 1], got 1.3");
  }
  EXPECT_THROW(makeSolver("el", {{"populaton", 10}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("el", {{"population", "many"}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("el", {{"fitness_proportionate", 2}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("el", {{"population", 1}}), std::invalid_argument);
  ElParams bad;
  bad.crossoverRate = -0.1;
  EXPECT_THROW(ElSolver{bad}, std::invalid_argument);
  // Every parameter survives the JSON round trip the registry uses.
  ElParams p;
  p.population = 77;
  p.mutationRate = 0.25;
  p.fitnessProportionate = false;
  p.maxHelp = 2;
  p.maxSubteam = 3;
  p.deleteAlternateWays = true;
  p.seed = 99;
  const ElParams q = elParamsFromJson(toJson(p));
  EXPECT_EQ(toJson(q), toJson(p));
  EXPECT_EQ(q.maxHelp, std::optional<int>(2));
  EXPECT_EQ(elParamNames().size(), toJson(q).size());
}

struct ElRun {
  SolveResult result;
  std::vector<ElGeneration> trace;
};

ElRun run(const Problem& p, ElParams params, std::optional<std::uint64_t> generations = {}) {
  ElSolver el(params);
  Termination t;
  if (generations) t.iterationLimit(*generations);
  ElRun r;
  r.result = el.solve(p, t);
  r.trace = el.trace();
  return r;
}

void expectSameTrace(const ElRun& a, const ElRun& b) {
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].bestFitness, b.trace[i].bestFitness) << i;
    EXPECT_EQ(a.trace[i].cost, b.trace[i].cost) << i;
    EXPECT_EQ(a.trace[i].complexity, b.trace[i].complexity) << i;
    EXPECT_EQ(a.trace[i].assigned, b.trace[i].assigned) << i;
    EXPECT_EQ(a.trace[i].meanFitness, b.trace[i].meanFitness) << i;
  }
  EXPECT_EQ(a.result.solution.nodes, b.result.solution.nodes);
  EXPECT_EQ(a.result.solution.edges, b.result.solution.edges);
}

TEST(ElSolver, SameSeedSameTraceWithOneAndTwoThreads) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    const Problem p = generateApplication(app, 10, 4);
    for (bool del : {false, true}) {
      ElParams one = small(5);
      one.threads = 1;
      one.deleteAlternateWays = del;
      one.fitnessProportionate = app != Application::B;  // tournament too
      one.noImprovement = 100;
      one.mutationRate = 0.2;                     // exercise mutation
      one.connectRate = one.csConnectRate = 0.4;  // sparse enough not to serve everyone at once
      ElParams two = one;
      two.threads = 2;
      const ElRun a = run(p, one), b = run(p, two);
      SCOPED_TRACE(std::string(applicationInfo(app).letter) + (del ? " delete_alternate_ways" : ""));
      expectSameTrace(a, b);
      EXPECT_GE(a.trace.size(), 2u);
    }
  }
  // A different seed gives a different run (on A at 10 robots, seeds 1-3 all differ).
  const Problem p = generateApplication(Application::A, 10, 4);
  ElParams s1 = small(1), s2 = small(2);
  s1.noImprovement = s2.noImprovement = 100;
  const ElRun a = run(p, s1, 4), b = run(p, s2, 4);
  bool differ = false;
  for (std::size_t i = 0; i < std::min(a.trace.size(), b.trace.size()); ++i)
    differ = differ || a.trace[i].meanFitness != b.trace[i].meanFitness;
  EXPECT_TRUE(differ);
}

TEST(ElSolver, EveryGenerationsPrunedBestIsValidAndMatchesItsTraceRow) {
  int generations = 0;
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    for (int robots : {5, 8}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const Problem p = generateApplication(app, robots, seed);
        ElParams params = small(seed);
        params.generations = 6;
        params.mutationRate = 0.1;
        params.deleteAlternateWays = seed == 2;
        params.fitnessProportionate = seed != 3;
        params.connectRate = params.csConnectRate = seed == 1 ? 0.8 : 0.35;  // some runs must evolve
        params.noImprovement = 100;
        ElSolver el(params);
        el.setHooks({.generation = [&](const ElGeneration& g, const TeamSolution& best) {
          const ValidationReport report = validate(p, best);
          ASSERT_TRUE(report.valid()) << applicationInfo(app).letter << robots << " seed " << seed << " generation "
                                      << g.generation << "\n"
                                      << dump(report);
          EXPECT_NEAR(report.figures.cost, g.cost, 1e-9);
          EXPECT_EQ(report.figures.assigned.size(), g.assigned);
          EXPECT_EQ(best.edges.size(), g.complexity);
          ++generations;
        }});
        const SolveResult r = el.solve(p, Termination{});
        const ValidationReport report = validate(p, r.solution);
        ASSERT_TRUE(report.valid()) << dump(report);
        EXPECT_EQ(r.figures.assigned, report.figures.assigned);
        EXPECT_EQ(r.status, r.figures.assigned.empty() ? SolveStatus::Timeout : SolveStatus::Feasible);
        // The answer is the best in the order of solutions among the generations' bests.
        for (const ElGeneration& g : el.trace()) EXPECT_GE(r.figures.assigned.size(), g.assigned);
      }
    }
  }
  EXPECT_GT(generations, 50);
}

TEST(ElSolver, ReachesCompleteSolutionsOnTheDissertationExampleAndOnAWithFiveRobots) {
  {
    const Problem p = dissertation();
    const ElRun r = run(p, ElParams{});
    EXPECT_TRUE(r.result.figures.complete);
    EXPECT_TRUE(validate(p, r.result.solution).valid());
    EXPECT_GE(r.result.figures.cost, 17.0 - 1e-9);  // the optimum (brute force, examples/dissertation)
    EXPECT_EQ(r.result.stats.extra["stop"], "all robots served");
    ElParams keepGoing;
    keepGoing.stopWhenComplete = false;
    keepGoing.noImprovement = 5;
    const ElRun k = run(p, keepGoing);
    EXPECT_TRUE(k.result.figures.complete);
    EXPECT_GT(k.trace.size(), r.trace.size());
    EXPECT_FALSE(isBetter(r.result.figures, k.result.figures));  // more generations never hurt the answer
  }
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Problem p = generateApplication(Application::A, 5, seed);
    ElParams params;
    params.seed = seed;
    const ElRun r = run(p, params);
    EXPECT_TRUE(r.result.figures.complete) << "seed " << seed;
    EXPECT_TRUE(validate(p, r.result.solution).valid());
  }
}

TEST(ElSolver, NeverBeatsTheExhaustiveOptimum) {
  int compared = 0, matched = 0;
  for (std::uint64_t seed = 1; seed <= 60 && compared < 15; ++seed) {
    Rng rng(seed);
    test::RandomProblemOptions o;
    o.maxRobots = 4;
    const Problem p = test::randomProblem(rng, o);
    const test::BruteForceResult best = test::bruteForceOptimum(p, false, 2'000'000);
    if (!best.exhausted || best.figures.assigned.empty()) continue;
    ElParams params = small(seed);
    const ElRun r = run(p, params);
    ASSERT_TRUE(validate(p, r.result.solution).valid());
    EXPECT_FALSE(isBetter(r.result.figures, best.figures)) << "seed " << seed;
    ++compared;
    matched += compareSolutions(r.result.figures, best.figures) == 0;
  }
  EXPECT_GE(compared, 10);
  RecordProperty("matched_optimum", matched);
  std::cout << "EL matched the exhaustive optimum on " << matched << " of " << compared << " small problems\n";
}

TEST(ElSolver, StopsOnTheBudgetAndReportsWhy) {
  const Problem p = generateApplication(Application::C, 12, 1);  // rarely complete with defaults
  ElParams params = small(3);
  params.generations = 50;
  params.noImprovement = 50;
  const ElRun r = run(p, params, 4);
  EXPECT_EQ(r.trace.size(), 4u);
  EXPECT_EQ(r.result.stats.stoppedBy, StopReason::IterationLimit);
  params.noImprovement = 3;
  const ElRun s = run(p, params);
  EXPECT_EQ(s.result.stats.extra["stop"], "no improvement");
  // -j generations after the last fitter best.
  std::size_t last = 0;
  for (std::size_t i = 1; i < s.trace.size(); ++i)
    if (s.trace[i].bestFitness > s.trace[last].bestFitness + 1e-12) last = i;
  EXPECT_EQ(s.trace.size() - 1 - last, 3u);
  // Elitism: the generation's best fitness never falls.
  for (std::size_t i = 1; i < s.trace.size(); ++i) EXPECT_GE(s.trace[i].bestFitness, s.trace[i - 1].bestFitness);
}

TEST(ElSolver, WarnsOnceWhenANormalisingMaximumIsExceeded) {
  const Problem p = generateApplication(Application::B, 10, 1);
  ElParams params = small(1);
  params.maxCost = 5;
  std::vector<std::string> warnings;
  ElSolver el(params);
  el.setHooks({.warning = [&](const std::string& w) { warnings.push_back(w); }});
  el.solve(p, Termination{});
  ASSERT_FALSE(warnings.empty());
  int cost = 0;
  for (const auto& w : warnings) cost += w.find("MAX_COST (-d 5)") != std::string::npos;
  EXPECT_EQ(cost, 1);
}

TEST(ElSolver, OverridesMssAndMth) {
  const Problem p = dissertation();
  ElParams params;
  params.maxSubteam = 1;  // nobody may be helped
  const ElRun r = run(p, params);
  EXPECT_EQ(r.result.figures.assigned.size(), 3u);  // r3, r4, r5 localise themselves
  EXPECT_TRUE(validate(withLimits(p, 1, std::nullopt), r.result.solution).valid());
}

// ---- command line ------------------------------------------------------------------

TEST(ElCli, SolveWritesAValidSolutionAndLearnStoresChunks) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto out = (dir.path() / "el.json").string();
  auto r =
      test::runCli({"solve", "--team", team, "--task", task, "--algo", "el", "--out", out, "-p", "80", "--seed", "3"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("el: feasible"), std::string::npos) << r.out;
  auto c = test::runCli({"check", "--team", team, "--task", task, "--solution", out});
  EXPECT_EQ(c.exitCode, 0) << c.out;
  std::ifstream in(out);
  const auto doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["algorithm"], "el");
  EXPECT_EQ(doc["stats"]["population"], 80);

  const auto repo = (dir.path() / "scs.db").string(), trace = (dir.path() / "trace.csv").string();
  r = test::runCli({"learn", "--team", team, "--task", task, "--repo", repo, "--trace", trace, "-p", "50", "-g", "5",
                    "-j", "5", "--progress"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("generation    0: best fitness"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("harvested"), std::string::npos);
  std::ifstream csv(trace);
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "generation,best_fitness,cost,complexity,assigned,fulfilled_types,elapsed_s,mean_fitness");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_GE(rows, 1);
  EXPECT_GT(openStore(repo)->chunkCount(), 0u);
}

TEST(ElCli, OptionsAreCheckedAndFPrintsTheSchemaCount) {
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  auto r = test::runCli({"solve", "--team", team, "--task", task, "-f"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("44 schema instances"), std::string::npos) << r.out;
  r = test::runCli({"learn", "--team", team, "--task", task, "--need-sum-schema"});
  EXPECT_NE(r.out.find("44 schema instances"), std::string::npos) << r.out;
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "el", "-m", "1.3", "--out", "x.json"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("mutation rate (-m) must be in [0, 1], got 1.3"), std::string::npos) << r.err;
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "-p", "10", "--out", "x.json"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--population applies to --algo el only"), std::string::npos) << r.err;
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "el", "-v", "3", "--out", "x.json"});
  EXPECT_EQ(r.exitCode, 2);
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "el"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--out is required"), std::string::npos);
  r = test::runCli({"learn", "--help"});
  for (const char* tag : {"-p,", "-g,", "-j,", "-k,", "-o,", "-r,", "-m,", "-v,", "-w,", "-c,",
                          "-x,", "-q,", "-u,", "-d,", "-y,", "-t,", "-e,", "-a,", "-b,", "-f,"})
    EXPECT_NE(r.out.find(tag), std::string::npos) << tag;
}

// Cut inside the initial population (poll k < population: nothing evaluated yet) and
// inside the first generation's evaluation (k past it): valid either way, cancelled, and
// the cut generation's evaluated individuals count.
TEST(ElSolver, CancelledInsideAGenerationKeepsWhatItEvaluated) {
  const Problem p = generateApplication(Application::A, 10, 4);
  ElParams params;
  params.population = 60;
  params.threads = 1;
  // The polls of the initial population and generation 0, which ends with the evaluation
  // of its individuals (one poll each).
  test::PollCounter count;
  const SolveResult whole = ElSolver(params).solve(p, Termination().iterationLimit(1).stopWhen(count.predicate()));
  ASSERT_FALSE(whole.figures.assigned.empty());
  ASSERT_GT(count.polls(), 2u * 60u);
  for (const std::uint64_t k : {std::uint64_t{10}, count.polls() - 30, count.polls() - 5}) {
    test::PollCounter stopAt(k);
    const SolveResult r = ElSolver(params).solve(p, Termination().stopWhen(stopAt.predicate()));
    ASSERT_TRUE(validate(p, r.solution).valid()) << "stopped at poll " << k;
    EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled) << "stopped at poll " << k;
    if (k < 60) {
      EXPECT_TRUE(r.solution.empty()) << "no individual was evaluated";
    } else {
      EXPECT_FALSE(r.figures.assigned.empty()) << "stopped at poll " << k;
    }
  }
}

}  // namespace
}  // namespace sbcorla
