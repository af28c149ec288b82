// The sensor-set local search (search/sensor_search.hpp): its parameters, the restricted
// teams it judges, determinism by seed, never better than the exhaustive optimum on small
// random problems, and the hand-built best solutions of application A (test_applications,
// HubSolutionsOfTheBenchmarkTeams) reached from CA's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/sensor_search.hpp"
#include "support/brute_force.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

TEST(SensorSearch, BadParametersAreRejected) {
  SensorSearchParams none;
  none.caTrials = none.raTrials = 0;
  EXPECT_THROW(SensorSearchSolver{none}, std::invalid_argument);
  SensorSearchParams small;
  small.potential.maxLocalNodes = 0;
  EXPECT_THROW(SensorSearchSolver{small}, std::invalid_argument);
  EXPECT_THROW(makeSolver("sensors", {{"kicks", 3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("sensors", {{"trials", -1}}), std::invalid_argument);
  EXPECT_NO_THROW(makeSolver("sensors", {{"trials", 0}, {"random_trials", 5}, {"patience", 0}}));

  const Problem p = generateApplication(Application::A, 5, 105);
  SensorSearchParams bad;
  bad.start = TeamSolution{};
  bad.start->add({0, *p.team.findSchema("ms_goto"), Role::None, kNoId});  // inputs unfed
  bad.start->connect(NodeRef::instance(0), NodeRef::goal(0), *p.team.findInfoType("f5"));
  EXPECT_THROW(SensorSearchSolver(bad).solve(p, Termination{}), std::invalid_argument);
  EXPECT_THROW(withSensors(p, {}), std::invalid_argument);
  std::vector<std::vector<SensorId>> foreign(p.team.robotCount());
  const RobotId blind = *p.team.findRobot("r2");  // comm only
  foreign[blind] = {*p.team.findSensor("gps")};
  EXPECT_THROW(withSensors(p, foreign), std::invalid_argument);
}

TEST(SensorSearch, RestrictedTeamsKeepIdsAndTheirSolutionsHold) {
  const Problem p = generateApplication(Application::A, 10, 110);
  const SensorId laser = *p.team.findSensor("laser");
  std::vector<std::vector<SensorId>> noLaser(p.team.robotCount());
  for (RobotId r = 0; r < p.team.robotCount(); ++r)
    for (SensorId s : p.team.robot(r).sensors)
      if (s != laser) noLaser[r].push_back(s);
  const Problem sub = withSensors(p, noLaser);
  ASSERT_EQ(sub.team.robotCount(), p.team.robotCount());
  ASSERT_EQ(sub.team.schemas().size(), p.team.schemas().size());
  for (SchemaId s = 0; s < p.team.schemas().size(); ++s) EXPECT_EQ(sub.team.schema(s).name, p.team.schema(s).name);
  for (RobotId r = 0; r < p.team.robotCount(); ++r) {
    EXPECT_EQ(sub.team.robot(r).id, p.team.robot(r).id);
    for (SchemaId s : sub.team.schemasOf(r)) {
      EXPECT_TRUE(p.team.hasSchema(r, s));
      const auto& needs = sub.team.schema(s).sensors;
      EXPECT_EQ(std::count(needs.begin(), needs.end(), laser), 0);
    }
  }
  // Cameras are enough to serve everyone here: CA's solution of the team without lasers is
  // a solution of the whole team, at the same cost, and turns no laser on.
  const SolveResult r = CaSolver(CaParams{50, {}, std::nullopt}).solve(sub, Termination{});
  ASSERT_TRUE(r.figures.complete);
  const ValidationReport onWhole = validate(p, r.solution);
  ASSERT_TRUE(onWhole.valid());
  EXPECT_TRUE(onWhole.figures.complete);
  EXPECT_DOUBLE_EQ(onWhole.figures.cost, r.figures.cost);
  for (const SchemaInstance& n : r.solution.nodes) {
    const auto& needs = p.team.schema(n.schema).sensors;
    EXPECT_EQ(std::count(needs.begin(), needs.end(), laser), 0);
  }
}

TEST(SensorSearch, SameSeedSameResult) {
  const Problem p = generateApplication(Application::A, 10, 110);
  for (const std::uint64_t seed : {1u, 7u}) {
    SensorSearchParams params;
    params.seed = seed;
    const SolveResult a = SensorSearchSolver(params).solve(p, Termination{});
    const SolveResult b = SensorSearchSolver(params).solve(p, Termination{});
    ASSERT_TRUE(validate(p, a.solution).valid());
    EXPECT_EQ(a.solution.nodes, b.solution.nodes) << "seed " << seed;
    EXPECT_EQ(a.solution.edges, b.solution.edges) << "seed " << seed;
    EXPECT_EQ(a.stats.iterations, b.stats.iterations) << "seed " << seed;
    EXPECT_EQ(a.stats.stoppedBy, StopReason::Completed);
    // A budget of sensor sets stops it at the same point too.
    const SolveResult c = SensorSearchSolver(params).solve(p, Termination{}.iterationLimit(25));
    const SolveResult d = SensorSearchSolver(params).solve(p, Termination{}.iterationLimit(25));
    EXPECT_EQ(c.stats.stoppedBy, StopReason::IterationLimit);
    EXPECT_EQ(c.stats.iterations, 25u);
    EXPECT_EQ(c.solution.nodes, d.solution.nodes) << "seed " << seed;
  }
}

TEST(SensorSearch, NeverInvalidNeverBetterThanTheOptimum) {
  int compared = 0, feasible = 0, optimal = 0, beatsCa = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    const Problem p = test::randomProblem(static_cast<std::uint64_t>(seed) * 104729, 3, 4);
    const auto exact = test::bruteForceOptimum(p, /*requireComplete=*/true, 1'000'000);
    if (!exact.exhausted) continue;
    SensorSearchParams params;
    params.seed = static_cast<std::uint64_t>(seed);
    const SolveResult s = SensorSearchSolver(params).solve(p, Termination{});
    ASSERT_TRUE(validate(p, s.solution).valid()) << "seed " << seed;
    ++compared;
    if (!exact.best) {  // no complete solution: it may not claim one
      EXPECT_FALSE(s.figures.complete) << "seed " << seed;
      continue;
    }
    ++feasible;
    // Short of a complete solution, a partial one (fewer robots served) is never better.
    EXPECT_GE(compareSolutions(s.figures, exact.figures), 0) << "seed " << seed;
    if (!s.figures.complete) continue;
    EXPECT_GE(s.figures.cost, exact.figures.cost - 1e-9) << "seed " << seed << ": better than the optimum";
    optimal += std::abs(s.figures.cost - exact.figures.cost) < 1e-9 ? 1 : 0;
    CaParams ca;
    ca.trials = 50;
    const SolveResult c = CaSolver(ca).solve(p, Termination{});
    beatsCa += c.figures.complete && s.figures.cost < c.figures.cost - 1e-9 ? 1 : 0;
  }
  std::printf(
      "sensor search on %d random problems (%d with a complete solution): optimal on %d, cheaper than CA "
      "with 50 orderings on %d\n",
      compared, feasible, optimal, beatsCa);
  EXPECT_GE(compared, 25);
}

// The best solutions known for application A (hubs: a camera robot localises from a gps
// partner and then localises three others) are what CA's orderings miss: 67 at 15 robots.
TEST(SensorSearch, ReachesApplicationAsBestKnownSolutions) {
  struct Case {
    int robots;
    double best;  // test_applications, HubSolutionsOfTheBenchmarkTeams (22 proven optimal)
  };
  for (const Case c : {Case{5, 22}, Case{10, 42}, Case{15, 63.5}}) {
    const Problem p = generateApplication(Application::A, c.robots, 100 + static_cast<std::uint64_t>(c.robots));
    const SolveResult s = SensorSearchSolver().solve(p, Termination{});
    ASSERT_TRUE(validate(p, s.solution).valid()) << p.team.name();
    ASSERT_TRUE(s.figures.complete) << p.team.name();
    EXPECT_DOUBLE_EQ(s.figures.cost, c.best) << p.team.name();
    const SolveResult ca = CaSolver(CaParams{2000, {}, std::nullopt}).solve(p, Termination{});
    EXPECT_LE(s.figures.cost, ca.figures.cost) << p.team.name();
    std::printf("%s: sensor search %.1f (%llu sensor sets), CA with 2000 orderings %.1f\n", p.team.name().c_str(),
                s.figures.cost, static_cast<unsigned long long>(s.stats.iterations), ca.figures.cost);
  }
}

// The exact solver improves its start with it (stat sensor_sets), unless told not to.
TEST(SensorSearch, ExactSolversWarmStartUsesIt) {
  const Problem p = generateApplication(Application::A, 5, 105);
  const SolveResult with = WarmStartedExactSolver().solve(p, Termination{}.timeLimit(3));
  ASSERT_TRUE(validate(p, with.solution).valid());
  EXPECT_GT(with.stats.extra.at("sensor_sets").get<std::uint64_t>(), 0u);
  WarmStartParams off;
  off.sensorSearchTrials = 0;
  const SolveResult without = WarmStartedExactSolver(off).solve(p, Termination{}.timeLimit(3));
  ASSERT_TRUE(validate(p, without.solution).valid());
  EXPECT_EQ(without.stats.extra.at("sensor_sets").get<std::uint64_t>(), 0u);
}

TEST(SensorSearchCli, SolvesFromAStartFile) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto ca = (dir.path() / "ca.json").string(), out = (dir.path() / "sensors.json").string();
  ASSERT_EQ(test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--out", ca}).exitCode, 0);
  const auto r = test::runCli(
      {"solve", "--team", team, "--task", task, "--algo", "sensors", "--start", ca, "--seed", "2", "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // CA's 18.5 (docs/search.md) improved to the hand-computed optimum 17.
  EXPECT_NE(r.out.find("sensors: feasible, 5 of 5 robots assigned, cost 17,"), std::string::npos) << r.out;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
  const auto misplaced =
      test::runCli({"solve", "--team", team, "--task", task, "--algo", "ra", "--start", ca, "--out", out});
  EXPECT_EQ(misplaced.exitCode, 2);
  EXPECT_NE(misplaced.err.find("--start applies to --algo exact, hybrid and sensors only"), std::string::npos)
      << misplaced.err;
}

}  // namespace
}  // namespace sbcorla
