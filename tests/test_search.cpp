// CA and RA (Algorithms 1 and 2): parameters, potential solutions, validity of every
// answer on every application, reproducibility, anytime behaviour.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "support/brute_force.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/stop_at_poll.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using test::dump;

TEST(SearchParams, BadParametersAreRejectedWithTheValue) {
  RaParams ra;
  ra.trials = 0;
  EXPECT_THROW(RaSolver{ra}, std::invalid_argument);
  CaParams ca;
  ca.potential.maxLocalNodes = 0;
  try {
    CaSolver{ca};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos);
  }
  EXPECT_THROW(makeSolver("cb"), std::invalid_argument);
  EXPECT_THROW(makeSolver("ca", {{"seed", 1}}), std::invalid_argument);  // CA is not random
  EXPECT_THROW(makeSolver("ra", {{"trials", -3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("ra", {{"trials", "many"}}), std::invalid_argument);
  EXPECT_NO_THROW(makeSolver("ra", {{"trials", 5}, {"seed", 9}}));
  EXPECT_THROW(Termination().timeLimit(-1), std::invalid_argument);
}

TEST(PotentialSolutions, DissertationExample) {
  const Problem p = dissertation();
  const auto all = enumeratePotentialSolutions(p);
  std::vector<std::string> got;
  for (const auto& ps : all) got.push_back(ps.describe(p.team));
  // The four minimal ways with subjects respected (docs/search.md maps them to Figure 3.3).
  const std::vector<std::string> expected = {
      "ps1_gps",
      "cs_other<-[h1 sends f2 about self]",
      "ps1_laser",
      "ps4(about h1) & ps5(about h1) & cs_own(about h1)<-[h1 sends f1 about h1]",
  };
  EXPECT_EQ(got, expected);
  auto indices = [&](const char* robot) { return potentialSolutionsFor(p.team, *p.team.findRobot(robot), all); };
  EXPECT_EQ(indices("r1"), (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(indices("r3"), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(indices("r5"), (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(all[0].localCost, 3.0);
  EXPECT_DOUBLE_EQ(all[3].localCost, 4.5);  // ps4 1 + ps5 1 + camera 2 + receive 0.5
}

TEST(PotentialSolutions, TheIndexGivesEachRobotWhatTheScanGives) {
  // potentialSolutionsByRobot finds through its index what checking every potential
  // solution against every robot finds (Algorithm 1, step 2), in the same order.
  std::vector<Problem> problems{dissertation()};
  for (const Application app : {Application::A, Application::B, Application::C, Application::D})
    problems.push_back(generateApplication(app, 12, 4));
  for (const Problem& p : problems) {
    const auto all = enumeratePotentialSolutions(p);
    const auto byRobot = potentialSolutionsByRobot(p.team, all);
    ASSERT_EQ(byRobot.size(), p.team.robotCount());
    std::size_t listed = 0;
    for (RobotId r = 0; r < p.team.robotCount(); ++r) {
      EXPECT_EQ(byRobot[r], potentialSolutionsFor(p.team, r, all)) << p.team.name() << " robot " << r;
      listed += byRobot[r].size();
    }
    EXPECT_GT(listed, 0u) << p.team.name();
  }
}

TEST(PotentialSolutions, SubjectsForbidLaundering) {
  // No potential solution lets a robot take a teammate's own position as its own: every
  // cs_other receive must be fed with f2 about the receiver.
  const Problem p = dissertation();
  for (const auto& ps : enumeratePotentialSolutions(p))
    for (const auto& d : ps.demands) {
      const auto& n = ps.nodes[d.receiveNode];
      const std::string& name = p.team.schema(n.schema).name;
      EXPECT_TRUE(name != "cs_other" || d.subject == kSelfRole);
      EXPECT_TRUE(name != "cs_own" || d.subject == d.sender);
    }
}

TEST(Ca, DissertationExampleAllOrderings) {
  const Problem p = dissertation();
  CaSolver ca;
  const auto r = ca.solve(p, Termination());
  ASSERT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Completed);
  const auto report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_TRUE(report.figures.complete);
  // Hand-traced in docs/search.md: greedily, r5 localises by laser (4.5 < 5 through r3)
  // before the camera it buys for helping r1 and r2 would make r3's help the cheaper way;
  // the optimum (17, examples/dissertation) needs that foresight. CA is locally optimal.
  EXPECT_NEAR(r.figures.cost, 18.5, 1e-9);
  EXPECT_EQ(r.stats.iterations, 120u);  // 5! orderings, none failing
}

TEST(Ra, FindsTheHandComputedOptimumOnTheDissertationExample) {
  const Problem p = dissertation();
  RaParams params;
  params.trials = 300;
  const auto r = RaSolver(params).solve(p, Termination());
  ASSERT_TRUE(validate(p, r.solution).valid());
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);  // examples/dissertation/README.md
}

TEST(Ra, SameSeedSameResultDifferentSeedsExplore) {
  const Problem p = generateApplication(Application::A, 8, 4);
  auto run = [&](std::uint64_t seed) {
    RaParams params;
    params.seed = seed;
    params.trials = 40;
    const auto r = RaSolver(params).solve(p, Termination());
    return solutionToJson(p, r.solution, "ra").dump();
  };
  EXPECT_EQ(run(11), run(11));
  std::set<std::string> distinct;
  for (std::uint64_t s = 1; s <= 6; ++s) distinct.insert(run(s));
  EXPECT_GT(distinct.size(), 1u);
}

TEST(Ra, UnservedFirstServesMoreWhereOrderingsLeaveRobotsOutSameSeedSameResult) {
  // Application D at 60 robots: within 100 orderings plain RA leaves robots unserved, while
  // orderings that put the best one's unserved robots first serve them all (measured with
  // the CLI: 57 against 60, both valid).
  const Problem p = generateApplication(Application::D, 60, 1);
  auto run = [&](double unservedFirst) {
    RaParams params;
    params.trials = 100;
    params.unservedFirst = unservedFirst;
    auto r = RaSolver(params).solve(p, Termination());
    const auto report = validate(p, r.solution);
    EXPECT_TRUE(report.valid()) << dump(report);
    EXPECT_EQ(compareSolutions(report.figures, r.figures), 0);
    return r;
  };
  const auto plain = run(0), squeaky = run(0.5);
  EXPECT_EQ(plain.stats.extra.at("unserved_first_orderings"), 0);
  EXPECT_GT(squeaky.stats.extra.at("unserved_first_orderings"), 0);
  EXPECT_LT(plain.figures.assigned.size(), p.team.robotCount());
  EXPECT_EQ(squeaky.figures.assigned.size(), p.team.robotCount());
  EXPECT_EQ(solutionToJson(p, run(0.5).solution, "ra").dump(), solutionToJson(p, squeaky.solution, "ra").dump());
  RaParams bad;
  bad.unservedFirst = 1.3;
  try {
    bad.validate();
    ADD_FAILURE() << "unserved_first 1.3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unserved_first"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1.3"), std::string::npos) << e.what();
  }
}

class EveryApplication : public ::testing::TestWithParam<std::tuple<Application, int>> {};

TEST_P(EveryApplication, CaAndRaSolutionsAreValidAndComplete) {
  const auto [app, robots] = GetParam();
  const std::uint64_t seeds = app == Application::B ? 3 : 12;  // B's CA is the slow one
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const Problem p = generateApplication(app, robots, seed);
    for (const char* algo : {"ca", "ra"}) {
      auto solver = makeSolver(algo, {{"trials", 6}});
      const auto r = solver->solve(p, Termination().timeLimit(20));
      const auto report = validate(p, r.solution);
      ASSERT_TRUE(report.valid()) << algo << " seed " << seed << "\n" << dump(report);
      EXPECT_EQ(compareSolutions(report.figures, r.figures), 0);
      // CA and RA return the best solution they met, partial ones included: a solution
      // when some robot was served, none otherwise.
      EXPECT_EQ(r.status == SolveStatus::Feasible, !report.figures.assigned.empty()) << algo;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AtoD, EveryApplication,
                         ::testing::Combine(::testing::Values(Application::A, Application::B, Application::C,
                                                              Application::D),
                                            ::testing::Values(5, 10, 15)),
                         [](const auto& p) {
                           return std::string(applicationInfo(std::get<0>(p.param)).letter) +
                                  std::to_string(std::get<1>(p.param));
                         });

TEST(Ca, SelfSufficientTeamIsSolvedOptimally) {
  // Every robot has GPS: nobody gains from help, and CA's answer is the sum of the
  // robots' own cheapest ways, 3 each (the brute-force optimum of such a team).
  Problem p = readProblem(test::conformanceDir() / "team4.yaml", test::conformanceDir() / "task.yaml");
  Team t;
  for (const auto& s : p.team.sensors()) t.addSensor(s);
  for (const auto& ty : p.team.infoTypes()) t.addInfoType(ty);
  for (const auto& sc : p.team.schemas()) t.addSchema(sc);
  const SensorId gps = *p.team.findSensor("gps"), comm = *p.team.findSensor("comm");
  for (const char* id : {"a", "b", "c", "d"}) t.addRobot({id, {std::min(gps, comm), std::max(gps, comm)}, "", ""});
  Problem q{std::move(t), p.task};
  const auto r = CaSolver().solve(q, Termination());
  ASSERT_TRUE(validate(q, r.solution).valid());
  EXPECT_NEAR(r.figures.cost, 12.0, 1e-9);
}

TEST(Ca, NoCompleteSolutionGivesTheBestPartialOne) {
  // max_subteam 2 and max_help 1 with two comm-only robots: r5 can help only one of them.
  const Problem p = readProblem(test::conformanceDir() / "team4_tight.yaml", test::conformanceDir() / "task.yaml");
  const auto best = test::bruteForceOptimum(p, /*requireComplete=*/false);
  ASSERT_TRUE(best.exhausted);
  ASSERT_LT(best.figures.assigned.size(), p.team.robotCount());
  ASSERT_FALSE(best.figures.assigned.empty());
  const auto r = CaSolver().solve(p, Termination());
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_TRUE(validate(p, r.solution).valid());
  EXPECT_EQ(r.figures.assigned.size(), best.figures.assigned.size());
  EXPECT_GE(r.figures.cost, best.figures.cost - 1e-9);
  RaParams params;
  params.trials = 50;
  const auto ra = RaSolver(params).solve(p, Termination());
  EXPECT_TRUE(validate(p, ra.solution).valid());
  EXPECT_EQ(ra.figures.assigned.size(), best.figures.assigned.size());
}

TEST(Ca, AnytimeStopsOnTheIterationBudgetWithTheBestSoFar) {
  const Problem p = generateApplication(Application::A, 12, 3);
  const auto r = CaSolver().solve(p, Termination().iterationLimit(25));
  EXPECT_EQ(r.stats.stoppedBy, StopReason::IterationLimit);
  EXPECT_EQ(r.stats.iterations, 25u);
  ASSERT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_TRUE(validate(p, r.solution).valid());
  EXPECT_GE(r.stats.firstSolutionSeconds, 0.0);
  // More orderings never give a worse answer.
  const auto longer = CaSolver().solve(p, Termination().iterationLimit(200));
  EXPECT_FALSE(isBetter(r.figures, longer.figures));
}

TEST(Ca, CancellationReturnsTheBestSoFar) {
  const Problem p = generateApplication(Application::D, 12, 1);
  std::atomic<bool> cancel{true};
  const auto r = CaSolver().solve(p, Termination().cancelOn(&cancel));
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled);
  EXPECT_EQ(r.status, SolveStatus::Timeout);
  EXPECT_TRUE(r.solution.empty());
}

TEST(Ca, ApplicationDNeedsManyOrderings) {
  // The help is exactly enough for the needy robots; CA's first orderings spend it on the
  // robots that could work alone, so the first ordering fails (the blow-up of chapter 5).
  const Problem p = generateApplication(Application::D, 8, 2);
  const auto first = CaSolver().solve(p, Termination().iterationLimit(1));
  EXPECT_FALSE(first.figures.complete);
  EXPECT_FALSE(first.figures.assigned.empty());  // it goes on past the robot it cannot serve
  EXPECT_TRUE(validate(p, first.solution).valid());
  const auto all = CaSolver().solve(p, Termination());
  ASSERT_EQ(all.status, SolveStatus::Feasible);
  EXPECT_TRUE(validate(p, all.solution).valid());
  EXPECT_GT(all.stats.iterations, 100u);
}

TEST(SolveCommand, WritesASolutionCheckAccepts) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const auto out = dir.path() / "s.json";
  for (const char* algo : {"ca", "ra"}) {
    const auto r = test::runCli({"solve", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(),
                                 "--algo", algo, "--out", out.string(), "--trials", "200"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find(std::string(algo) + ": feasible, 5 of 5 robots assigned"), std::string::npos) << r.out;
    const auto c = test::runCli({"check", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(),
                                 "--solution", out.string()});
    EXPECT_EQ(c.exitCode, 0) << c.out;
    const auto j = nlohmann::json::parse(test::readText(out));
    EXPECT_EQ(j.at("algorithm"), algo);
    for (const char* k : {"first_solution_s", "elapsed_s", "iterations", "potential_solutions", "orderings_evaluated"})
      EXPECT_TRUE(j.at("stats").contains(k)) << k;
  }
  const auto bad = test::runCli({"solve", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(),
                                 "--algo", "zz", "--out", out.string()});
  EXPECT_EQ(bad.exitCode, 2);
  const auto pot =
      test::runCli({"potential", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string()});
  EXPECT_EQ(pot.exitCode, 0);
  EXPECT_NE(pot.out.find("solutions: 4"), std::string::npos) << pot.out;
}

// Cancelled at every k-th point where CA or RA polls its termination (between robots and
// inside one robot's helper search), on a team where one ordering takes many polls: the
// answer is valid, says it was cancelled and keeps what the cut ordering served.
TEST(Asymtre, CancelledInsideAnOrderingReturnsAValidPartialSolution) {
  const Problem p = generateApplication(Application::B, 25, 2);
  for (const char* algo : {"ca", "ra"}) {
    test::PollCounter count;
    const auto whole = makeSolver(algo, {{"trials", 1}})->solve(p, Termination().stopWhen(count.predicate()));
    ASSERT_GT(count.polls(), 20u) << algo;
    std::size_t servedBefore = 0;
    for (std::uint64_t k = 1; k < count.polls(); k += std::max<std::uint64_t>(1, count.polls() / 12)) {
      test::PollCounter stopAt(k);
      const auto r = makeSolver(algo, {{"trials", 1}})->solve(p, Termination().stopWhen(stopAt.predicate()));
      ASSERT_TRUE(validate(p, r.solution).valid()) << algo << " stopped at poll " << k;
      EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled) << algo << " stopped at poll " << k;
      // The same ordering cut later has served at least as many robots.
      EXPECT_GE(r.figures.assigned.size(), servedBefore) << algo << " stopped at poll " << k;
      servedBefore = r.figures.assigned.size();
    }
    EXPECT_LE(servedBefore, whole.figures.assigned.size()) << algo;
  }
}

}  // namespace
}  // namespace sbcorla
