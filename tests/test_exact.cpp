// The exact optimiser (exact/exact_solver.hpp): the test trio (bad parameters, the same
// answer every time, valid and optimal against the exhaustive reference), every heuristic
// no better than its optimum, anytime behaviour under a time limit, start solutions, and
// the CLI.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/hybrid.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/util/memory.hpp"
#include "support/brute_force.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"
#include "support/stop_at_poll.hpp"

namespace sbcorla {
namespace {

using test::dissertation;

// `--algo exact`: the exact solver with its warm starts.
SolveResult solveExact(const Problem& p, WarmStartParams params = {}, Termination t = {}) {
  return WarmStartedExactSolver(std::move(params)).solve(p, t);
}

void expectValid(const Problem& p, const SolveResult& r, const std::string& what) {
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << what << "\n" << test::dump(report);
  EXPECT_EQ(report.figures.assigned, r.figures.assigned) << what;
  EXPECT_NEAR(report.figures.cost, r.figures.cost, 1e-9) << what;
}

TEST(Exact, BadParametersAreRejected) {
  EXPECT_THROW(makeSolver("exact", {{"gap", 1.3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"gap", -0.1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"gap", "small"}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"enumeration_share", 0}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"max_flows", 0}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"max_flows", -3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"start", 5}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"trials", 5}}), std::invalid_argument);  // not one of its keys
  EXPECT_THROW(makeSolver("exact", {{"warm_start_random_trials", -1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"warm_start_share", 1.5}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"sensor_search_share", 1.5}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"sensor_search_trials", -1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"gap", 2}}), std::invalid_argument);
  // A start solution that breaks a rule is misuse.
  const Problem p = dissertation();
  TeamSolution broken = test::dissertationSolution(p);
  broken.edges.pop_back();
  ExactParams e;
  e.start = broken;
  EXPECT_THROW(solveExact(p, e), std::invalid_argument);
}

TEST(Exact, ProvesTheDissertationsOptimum) {
  const Problem p = dissertation();
  const SolveResult r = solveExact(p);
  expectValid(p, r, "dissertation");
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_TRUE(r.stats.extra["proven_optimal"].get<bool>());
  EXPECT_EQ(r.figures.assigned.size(), 5u);
  // The hand-built optimum of examples/dissertation, and the exhaustive reference's.
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  const auto brute = test::bruteForceOptimum(p, false);
  ASSERT_TRUE(brute.exhausted);
  EXPECT_EQ(compareSolutions(r.figures, brute.figures), 0)
      << "exact " << r.figures.cost << " p " << r.figures.successProbability << ", brute force " << brute.figures.cost
      << " p " << brute.figures.successProbability;
  EXPECT_DOUBLE_EQ(r.stats.extra["gap"].get<double>(), 0.0);
  EXPECT_NEAR(r.stats.extra["cost_lower_bound"].get<double>(), 17.0, 1e-6);
}

// What a placed node produces: (robot, type, subject, sent), as the enumeration sees items.
std::tuple<RobotId, TypeId, RobotId, bool> producedItem(const Team& team, const SchemaInstance& i) {
  const Schema& s = team.schema(i.schema);
  if (i.role == Role::Receive) return {i.robot, s.receive, i.about == kNoId ? i.robot : i.about, false};
  const TypeId t = i.role == Role::Send ? s.send : s.output;
  return {i.robot, t, team.isOther(t) ? i.about : i.robot, i.role == Role::Send};
}

TEST(Exact, NoFlowExceedsMssOrDerivesAnItemFromItself) {
  for (const Problem& p : {generateApplication(Application::A, 5, 105), generateApplication(Application::B, 3, 7),
                           generateApplication(Application::D, 6, 3)}) {
    const FlowSet fs = enumerateFlows(p);
    ASSERT_TRUE(fs.complete) << p.team.name();
    std::size_t flows = 0;
    for (const auto& perRobot : fs.flows)
      for (const auto& perType : perRobot)
        for (const Flow& f : perType) {
          ++flows;
          EXPECT_LE(f.robots.size(), static_cast<std::size_t>(p.team.limits().maxSubteam));
          // Along every path from the root down, no item appears twice.
          std::vector<std::tuple<RobotId, TypeId, RobotId, bool>> onPath;
          bool repeated = false;
          const auto walk = [&](const auto& self, std::uint32_t pid) -> void {
            const auto it = producedItem(p.team, fs.instances[fs.placed[pid].instance]);
            if (std::find(onPath.begin(), onPath.end(), it) != onPath.end()) repeated = true;
            onPath.push_back(it);
            for (std::uint32_t feed : fs.placed[pid].feeds) self(self, feed);
            onPath.pop_back();
          };
          walk(walk, f.root);
          EXPECT_FALSE(repeated) << p.team.name() << ": a flow of robot " << f.robots.front()
                                 << " derives an item from itself";
        }
    EXPECT_GT(flows, 0u);
  }
}

TEST(Exact, EqualsTheExhaustiveOptimumOnSmallRandomProblems) {
  int compared = 0, partial = 0, withFlowsFixed = 0;  // partial: the optimum leaves some robot unserved
  for (int seed = 1; seed <= 40; ++seed) {
    const Problem p = test::randomProblem(static_cast<std::uint64_t>(seed) * 7919, 2, 4);
    const auto brute = test::bruteForceOptimum(p, false, 2'000'000);
    if (!brute.exhausted) continue;  // too big for the reference: no verdict
    // Some random problems have many thousands of flows (seed 27 had 24,658), where CBC
    // needs minutes: those get a budget and, without a proof, only "not better than the
    // optimum" (the budget, not the answer, depends on the machine's speed).
    const SolveResult r = solveExact(p, {}, Termination{}.timeLimit(5));
    expectValid(p, r, "seed " + std::to_string(seed));
    // The Lagrangian bound (on complete solutions) holds, and the flows it removed did not
    // remove the optimum (the comparison below).
    if (r.stats.extra.contains("lagrangian_cost_bound") && brute.figures.assigned.size() == p.team.robotCount()) {
      EXPECT_LE(r.stats.extra["lagrangian_cost_bound"].get<double>(), brute.figures.cost + 1e-6) << "seed " << seed;
    }
    if (r.stats.extra["flows_fixed"].get<std::size_t>() > 0) ++withFlowsFixed;
    if (r.status != SolveStatus::Optimal && r.status != SolveStatus::Infeasible) {
      EXPECT_GE(compareSolutions(r.figures, brute.figures), 0) << "seed " << seed << ": better than the optimum";
      continue;
    }
    EXPECT_TRUE(r.stats.extra["enumeration_complete"].get<bool>()) << "seed " << seed << ": proven without every flow";
    EXPECT_EQ(r.figures.assigned.size(), brute.figures.assigned.size()) << "seed " << seed;
    EXPECT_NEAR(r.figures.cost, brute.figures.cost, 1e-9) << "seed " << seed;
    EXPECT_NEAR(r.figures.successProbability, brute.figures.successProbability, 1e-9) << "seed " << seed;
    ++compared;
    if (brute.figures.assigned.size() < p.team.robotCount()) ++partial;
  }
  std::printf(
      "exact = exhaustive optimum on %d of 40 random problems (%d where not every robot can be served; the others "
      "unproven in 5 s or too big for the reference); the Lagrangian bound removed flows in %d\n",
      compared, partial, withFlowsFixed);
  EXPECT_GE(compared, 20);
  EXPECT_GE(partial, 5);         // partial optima are proven, not only complete ones
  EXPECT_GE(withFlowsFixed, 5);  // the removal is exercised
}

TEST(Exact, SameAnswerEveryTime) {
  const Problem p = generateApplication(Application::D, 8, 3);
  const SolveResult a = solveExact(p), b = solveExact(p);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(compareSolutions(a.figures, b.figures), 0);
  EXPECT_EQ(solutionToJson(p, a.solution, "exact").dump(), solutionToJson(p, b.solution, "exact").dump());
}

// Property: no heuristic beats the proven optimum, on random problems and on applications
// C and D, where the exact solver proves optimality quickly.
TEST(Exact, NoHeuristicIsBetterThanTheOptimum) {
  std::vector<Problem> problems;
  for (int seed = 1; seed <= 12; ++seed) {
    problems.push_back(test::randomProblem(static_cast<std::uint64_t>(seed) * 15485863, 3, 5));
  }
  for (int n : {4, 6, 8}) {
    problems.push_back(generateApplication(Application::C, n, 1));
    problems.push_back(generateApplication(Application::D, n, 1));
  }
  problems.push_back(dissertation());
  int proven = 0;
  for (const Problem& p : problems) {
    const SolveResult exact = solveExact(p, {}, Termination{}.timeLimit(5));
    expectValid(p, exact, p.team.name());
    if (exact.status != SolveStatus::Optimal) continue;
    ++proven;
    nlohmann::json el = {{"seed", 2}, {"population", 40}, {"generations", 15}, {"threads", 1}};
    for (const auto& [algo, params] : {std::pair<std::string, nlohmann::json>{"ca", {{"trials", 200}}},
                                       {"ra", {{"trials", 300}, {"seed", 4}}},
                                       {"sensors", {{"seed", 3}}},
                                       {"el", el}}) {
      const SolveResult h = makeSolver(algo, params)->solve(p, Termination{}.timeLimit(20));
      expectValid(p, h, algo + " on " + p.team.name());
      EXPECT_GE(compareSolutions(h.figures, exact.figures), 0)
          << algo << " beats the proven optimum on " << p.team.name() << ": " << h.figures.cost << " < "
          << exact.figures.cost;
    }
  }
  EXPECT_GE(proven, 12);
}

TEST(Exact, TimeLimitedRunReturnsAValidIncumbentAndABound) {
  // Application A's flows multiply through helper chains: no proof within a second.
  const Problem p = generateApplication(Application::A, 6, 1);
  const SolveResult ca = CaSolver().solve(p, Termination{}.timeLimit(5));
  ASSERT_FALSE(ca.solution.empty());
  ExactParams e;
  e.start = ca.solution;
  const SolveResult r = solveExact(p, e, Termination{}.timeLimit(1));
  expectValid(p, r, "A-6");
  EXPECT_GE(compareSolutions(ca.figures, r.figures), 0) << "worse than its start";
  EXPECT_GE(r.stats.firstSolutionSeconds, 0.0);
  ASSERT_TRUE(r.stats.extra["cost_lower_bound"].is_number()) << r.stats.extra.dump();
  const double bound = r.stats.extra["cost_lower_bound"].get<double>();
  EXPECT_LE(bound, r.figures.cost + 1e-9);
  EXPECT_GE(bound, completeCostLowerBound(p) - 1e-9);
  const double gap = r.stats.extra["gap"].get<double>();
  EXPECT_NEAR(gap, (r.figures.cost - bound) / r.figures.cost, 1e-9);
  if (r.status != SolveStatus::Optimal) {
    EXPECT_FALSE(r.stats.extra["proven_optimal"].get<bool>());
  }
}

// Whatever a budget lets it prove must hold for the proven optimum: its cost bound is
// never above the optimum's cost, its bound on robots never below the optimum's robots.
// (On D-25 a bound read from the wrong LP once claimed a gap of 0 after 30 s; that case
// needs 30 s of CBC, too long for a test, so this checks the invariant on small budgets.)
TEST(Exact, BoundsUnderAnyBudgetHoldForTheOptimum) {
  for (const auto& [n, seed] : {std::pair{10, 1}, {12, 2}, {12, 3}}) {
    const Problem p = generateApplication(Application::D, n, static_cast<std::uint64_t>(seed));
    const SolveResult optimum = solveExact(p, {}, Termination{}.timeLimit(120));
    ASSERT_EQ(optimum.status, SolveStatus::Optimal) << p.team.name();
    for (double budget : {0.02, 0.1, 0.4}) {
      WarmStartParams e;
      e.warmStartTrials = 0;  // bounds from the model alone
      const SolveResult r = solveExact(p, e, Termination{}.timeLimit(budget));
      expectValid(p, r, p.team.name());
      EXPECT_GE(compareSolutions(r.figures, optimum.figures), 0);
      EXPECT_GE(r.stats.extra["assigned_upper_bound"].get<std::size_t>(), optimum.figures.assigned.size());
      const auto& bound = r.stats.extra["cost_lower_bound"];
      if (bound.is_number() && r.figures.assigned.size() == optimum.figures.assigned.size()) {
        EXPECT_LE(bound.get<double>(), optimum.figures.cost + 1e-6) << p.team.name() << " budget " << budget;
      }
    }
  }
}

TEST(Exact, StartsFromAnotherSolversSolution) {
  const Problem p = dissertation();
  ExactParams e;
  e.start = test::dissertationSolution(p);  // optimal already: the proof is what remains
  const SolveResult r = solveExact(p, e);
  expectValid(p, r, "dissertation from its optimum");
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  EXPECT_EQ(r.stats.extra["starts"].get<int>(), 1);
  // With CA's 18.5 as the start the optimum is still found.
  e.start = CaSolver().solve(p, Termination{}).solution;
  const SolveResult fromCa = solveExact(p, e);
  EXPECT_EQ(fromCa.status, SolveStatus::Optimal);
  EXPECT_NEAR(fromCa.figures.cost, 17.0, 1e-9);
}

// The exact solver runs no other search: its incumbents come from its caller, asked for
// once its flows are enumerated; an invalid one is ignored.
TEST(Exact, TakesItsCallersIncumbentAndRunsNoSearchOfItsOwn) {
  const Problem p = dissertation();
  ExactSolver exact;
  int asked = 0;
  exact.setIncumbentSource([&]() -> std::optional<TeamSolution> {
    ++asked;
    return test::dissertationSolution(p);
  });
  std::vector<double> reported;
  const SolveResult r = exact.solve(p, Termination{}, [&](const ProgressEvent& e) {
    if (e.improved) reported.push_back(e.best->cost);
  });
  EXPECT_EQ(asked, 1);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  EXPECT_EQ(r.stats.extra["starts"].get<int>(), 1);
  ASSERT_FALSE(reported.empty());
  EXPECT_NEAR(reported.front(), 17.0, 1e-9) << "its first solution is the caller's, not CA's 18.5";
  ASSERT_TRUE(r.bound.has_value());
  EXPECT_EQ(r.bound->assignedUpper, 5u);
  EXPECT_NEAR(r.bound->costLower.value_or(-1), 17.0, 1e-6);

  TeamSolution broken = test::dissertationSolution(p);
  broken.edges.pop_back();
  ExactSolver ignoring;
  ignoring.setIncumbentSource([&]() -> std::optional<TeamSolution> { return broken; });
  const SolveResult alone = ignoring.solve(p, Termination{});
  EXPECT_EQ(alone.stats.extra["starts"].get<int>(), 0);
  EXPECT_EQ(alone.status, SolveStatus::Optimal);  // CBC alone still proves 17
  EXPECT_NEAR(alone.figures.cost, 17.0, 1e-9);
}

// `--algo exact` as a portfolio member (an incumbent source set) runs no warm start.
TEST(Exact, AsAPortfolioMemberItLeavesTheStartsToTheOthers) {
  const Problem p = dissertation();
  WarmStartedExactSolver standalone;
  const SolveResult own = standalone.solve(p, Termination{});
  EXPECT_GT(own.stats.extra.at("sensor_sets").get<std::uint64_t>(), 0u);
  WarmStartedExactSolver member;
  int asked = 0;
  member.setIncumbentSource([&]() -> std::optional<TeamSolution> {
    ++asked;
    return std::nullopt;
  });
  const SolveResult r = member.solve(p, Termination{});
  EXPECT_EQ(asked, 1);
  EXPECT_FALSE(r.stats.extra.contains("sensor_sets"));
  EXPECT_EQ(r.stats.extra["starts"].get<int>(), 0);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_EQ(compareSolutions(r.figures, own.figures), 0);
}

TEST(Exact, RandomWarmStartIsTheFirstIncumbentWithoutCa) {
  const Problem p = generateApplication(Application::D, 8, 2);
  WarmStartParams e;
  e.warmStartTrials = 0;  // no CA: RA's orderings give the first incumbent
  e.warmStartRandomTrials = 300;
  e.seed = 4;
  std::optional<SolutionFigures> first;
  const SolveResult r = WarmStartedExactSolver(e).solve(p, Termination{}, [&](const ProgressEvent& ev) {
    if (ev.improved && ev.best && !first) first = *ev.best;
  });
  expectValid(p, r, "exact from RA's start");
  RaParams ra;
  ra.trials = 300;
  ra.seed = 4;
  const SolveResult alone = RaSolver(ra).solve(p, Termination{});
  ASSERT_FALSE(alone.figures.assigned.empty());
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(compareSolutions(*first, alone.figures), 0);     // the same seed, the same orderings
  EXPECT_LE(compareSolutions(r.figures, alone.figures), 0);  // and never worse than it
}

TEST(Exact, HybridStopsAtTheExactMembersProof) {
  const Problem p = generateApplication(Application::D, 8, 2);
  const SolveResult exact = solveExact(p);
  ASSERT_EQ(exact.status, SolveStatus::Optimal);
  HybridSolver hybrid(HybridParams{{"ca", "ra", "exact"}, 1, 0, ""});
  const SolveResult r = hybrid.solve(p, Termination{}.timeLimit(60));
  expectValid(p, r, "hybrid");
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_EQ(compareSolutions(r.figures, exact.figures), 0);
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Completed);  // stopped by the proof, not the clock
}

TEST(ExactCli, SolvesWithAStartAndRejectsMisplacedOptions) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto ca = (dir.path() / "ca.json").string(), out = (dir.path() / "exact.json").string();
  ASSERT_EQ(test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--out", ca}).exitCode, 0);
  const auto r = test::runCli(
      {"solve", "--team", team, "--task", task, "--algo", "exact", "--start", ca, "--gap", "0", "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("exact: optimal, 5 of 5 robots assigned, cost 17,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("proven optimal"), std::string::npos) << r.out;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
  const auto misplaced =
      test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--gap", "0.1", "--out", out});
  EXPECT_EQ(misplaced.exitCode, 2);
  EXPECT_NE(misplaced.err.find("--gap applies to --algo exact and hybrid only"), std::string::npos) << misplaced.err;
}

TEST(ExactCli, SetPassesRegistryParametersAndRejectsUnknownOnes) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto out = (dir.path() / "out.json").string();
  const auto one =
      test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--set", "trials=1", "--out", out});
  ASSERT_EQ(one.exitCode, 0) << one.err;
  const auto stats = nlohmann::json::parse(test::readText(out))["stats"];
  EXPECT_EQ(stats["orderings_evaluated"], 1);  // the parameter reached the solver
  EXPECT_EQ(stats["stopped_by"], "iteration_limit");
  std::filesystem::remove(out);
  for (const auto& [setting, message] :
       {std::pair{"nosuch=1", "--algo ca has no parameter 'nosuch' (it has: trials, max_local_nodes)"},
        std::pair{"trials", "--set expects KEY=VALUE, got 'trials'"}}) {
    const auto r =
        test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--set", setting, "--out", out});
    EXPECT_EQ(r.exitCode, 2) << setting;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const auto bad =
      test::runCli({"solve", "--team", team, "--task", task, "--algo", "exact", "--set", "max_flows=0", "--out", out});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("flow limits must be >= 1"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing half-written
}

// A memory budget the charged bound's candidates would pass: the bound gives up at once
// (memory already past the pressure share), says so, and the search still returns a
// valid best solution; a budget already passed stops a search at once, validly.
TEST(Exact, AMemoryBudgetTooSmallForTheBoundStillYieldsTheBestSolution) {
  const Problem p = generateApplication(Application::B, 10, 1);
  const std::uint64_t resident = residentMemoryBytes();
  ASSERT_GT(resident, 0u) << "no /proc/self/statm";
  // The pressure share (a thousandth of the limit) is passed now; the limit is far.
  const std::uint64_t limit = resident + (std::uint64_t{4} << 30);
  const SolveResult r = solveExact(p, {}, Termination().memoryLimit(limit, 1e-3).timeLimit(60));
  expectValid(p, r, "B10 under a memory budget");
  std::printf("under a budget of %.0f MB: stopped by %s, charged bound %s\n", static_cast<double>(limit) / 1048576.0,
              std::string(stopReasonName(r.stats.stoppedBy)).c_str(),
              r.stats.extra.value("charged_cost_bound", nlohmann::json()).dump().c_str());
  EXPECT_NE(r.stats.stoppedBy, StopReason::MemoryLimit);
  ASSERT_TRUE(r.stats.extra.contains("charged_cost_bound"));
  EXPECT_TRUE(r.stats.extra["charged_cost_bound"].is_string()) << r.stats.extra["charged_cost_bound"].dump();
  EXPECT_FALSE(r.figures.assigned.empty());
  const SolveResult byLimit = CaSolver().solve(p, Termination().memoryLimit(1));
  EXPECT_EQ(byLimit.stats.stoppedBy, StopReason::MemoryLimit);
  EXPECT_TRUE(validate(p, byLimit.solution).valid());
}

// Stopped at the k-th poll for every k of a whole run (a point in its work, not in time):
// inside the warm starts, the enumeration, the bounds, the model's construction and CBC.
// Every answer is valid, cancelled unless the run had ended, and never better than the
// whole run's proven optimum. Stops before the model is finished leave it cut (and
// unsolved); the later ones fall inside CBC.
TEST(Exact, CancelledAtAnyPollReturnsAValidSolution) {
  const Problem p = dissertation();
  test::PollCounter count;
  const SolveResult whole = solveExact(p, {}, Termination().stopWhen(count.predicate()));
  ASSERT_EQ(whole.status, SolveStatus::Optimal);
  const std::uint64_t polls = count.polls();
  ASSERT_GT(polls, 10u);
  int modelCut = 0, runs = 0;
  const std::uint64_t stride = std::max<std::uint64_t>(1, polls / 150);
  for (std::uint64_t k = 1; k <= polls; k += (k < 50 ? 1 : stride)) {
    test::PollCounter stopAt(k);
    const SolveResult r = solveExact(p, {}, Termination().stopWhen(stopAt.predicate()));
    expectValid(p, r, "stopped at poll " + std::to_string(k) + " of " + std::to_string(polls));
    EXPECT_GE(compareSolutions(r.figures, whole.figures), 0) << "poll " << k;
    if (r.status != SolveStatus::Optimal) {
      EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled) << "poll " << k;
    }
    if (r.stats.extra.value("model_cut", false)) ++modelCut;
    ++runs;
  }
  std::printf("%d stops over %llu polls; %d before the model was finished\n", runs,
              static_cast<unsigned long long>(polls), modelCut);
  EXPECT_GT(modelCut, 0);
  EXPECT_LT(modelCut, runs);
}

}  // namespace
}  // namespace sbcorla
