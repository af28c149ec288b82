// The charged lower bound (src/exact/charged_bound.hpp): never above the cheapest complete
// solution, which the exhaustive search of tests/support/brute_force.hpp finds on small
// random problems and the exact solver proves on the applications' small teams; and close
// to the best known cost where it is meant to help (application B at 10 robots).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "charged_bound.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/util/random.hpp"
#include "support/brute_force.hpp"
#include "support/random_problem.hpp"
#include "support/stop_at_poll.hpp"
#include "team_orbits.hpp"

namespace sbcorla {
namespace {

TEST(ChargedBound, NeverAboveTheCheapestCompleteSolution) {
  int compared = 0, infeasible = 0;
  for (int seed = 1; seed <= 60; ++seed) {
    const Problem p = test::randomProblem(static_cast<std::uint64_t>(seed) * 7919, 2, 4);
    const auto brute = test::bruteForceOptimum(p, true, 2'000'000);
    if (!brute.exhausted) continue;
    const detail::ChargedBound b = detail::chargedCostLowerBound(p);
    ASSERT_EQ(b.perRobot.size(), p.team.robotCount());
    EXPECT_TRUE(b.complete);
    if (!brute.best) {  // no complete solution: any bound holds, infinite is allowed
      ++infeasible;
      continue;
    }
    EXPECT_LE(b.cost, brute.figures.cost + 1e-9) << "seed " << seed;
    ++compared;
  }
  std::printf("charged bound <= cheapest complete solution on %d random problems (%d without one)\n", compared,
              infeasible);
  EXPECT_GE(compared, 20);
}

/// A random problem with copies of its robots (same sensors, so the orbits have several
/// members) and MSS 2, so that the reduced teams of the orbit bound are smaller than the team.
Problem withCopies(std::uint64_t stream) {
  Problem p = test::randomProblem(stream, 2, 3);
  const std::size_t n = p.team.robotCount();
  for (std::size_t r = 0; r < n && p.team.robotCount() < 4; ++r) {
    Robot copy = p.team.robot(static_cast<RobotId>(r));
    copy.id += "-copy";
    copy.type.clear();
    p.team.addRobot(std::move(copy));
  }
  p.team.setLimits({2, p.team.limits().maxHelp});
  return p;
}

// With copies, orbits and MSS 2: each variant of the bound (orbits or the whole team, with
// and without the cycle rows, each rule) stays below the exhaustive optimum, and so do the
// per-robot minima for the robots an optimal partial solution serves.
TEST(ChargedBound, EveryVariantBelowTheOptimumOfTeamsWithCopies) {
  int complete = 0, partial = 0, reduced = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const Problem p = withCopies(static_cast<std::uint64_t>(seed) * 104729);
    const auto orbits = detail::robotOrbits(p.team);
    for (RobotId r = 0; r < p.team.robotCount(); ++r)
      if (detail::reducedTeamFor(p, orbits, r).problem.team.robotCount() < p.team.robotCount() + 1) ++reduced;
    const auto brute = test::bruteForceOptimum(p, false, 1'000'000);
    if (!brute.exhausted || brute.figures.assigned.empty()) continue;
    const bool all = brute.figures.assigned.size() == p.team.robotCount();
    for (const bool orbitsOn : {true, false}) {
      detail::ChargedBoundParams params;
      params.orbits = orbitsOn;
      if (all) EXPECT_LE(detail::chargedCostLowerBound(p, nullptr, params).cost, brute.figures.cost + 1e-9) << seed;
    }
    // Without prices each robot's share is its own minimum: those of the served robots add
    // up to a bound on serving them, whoever else is served (each rule, with its cycle rows).
    detail::ChargedBoundParams params;
    params.lagrangianIterations = 0;
    for (std::size_t k = 0; k < params.rules.size(); ++k) {
      detail::ChargedBoundParams one = params;
      one.rules = {params.rules[k]};
      const detail::ChargedBound b = detail::chargedCostLowerBound(p, nullptr, one);
      double served = 0;
      for (RobotId r : brute.figures.assigned) served += b.perRobot[r];
      EXPECT_LE(served, brute.figures.cost + 1e-9) << "seed " << seed << " rule " << k;
    }
    ++(all ? complete : partial);
  }
  std::printf("charged bounds <= optimum: %d complete, %d partial optima; %d robots on reduced teams\n", complete,
              partial, reduced);
  EXPECT_GE(complete, 5);
  EXPECT_GE(partial, 2);
  EXPECT_GT(reduced, 0);
}

// Stopped at any poll of its termination, the bound is still a bound, and the same input
// gives the same bound.
TEST(ChargedBound, ValidWhenCancelledAtAnyPollAndDeterministic) {
  const Problem p = generateApplication(Application::D, 6, 106);
  const SolveResult optimum = WarmStartedExactSolver().solve(p, Termination{}.timeLimit(60));
  ASSERT_EQ(optimum.status, SolveStatus::Optimal);
  test::PollCounter count;
  Termination counting;
  counting.stopWhen(count.predicate());
  const detail::ChargedBound full = detail::chargedCostLowerBound(p, &counting);
  ASSERT_TRUE(full.complete);
  EXPECT_LE(full.cost, optimum.figures.cost + 1e-9);
  EXPECT_EQ(detail::chargedCostLowerBound(p).cost, full.cost);
  const std::uint64_t polls = count.polls();
  ASSERT_GT(polls, 10u);
  for (std::uint64_t k = 1; k <= polls; k += std::max<std::uint64_t>(1, polls / 40)) {
    test::PollCounter at(k);
    Termination t;
    t.stopWhen(at.predicate());
    const detail::ChargedBound b = detail::chargedCostLowerBound(p, &t);
    EXPECT_GE(b.cost, 0) << "poll " << k;
    EXPECT_LE(b.cost, optimum.figures.cost + 1e-9) << "poll " << k;
  }
}

// At 100 robots (D, seed 1), where help is short: the bound holds against a plan, and the
// MTH prices bring it within 2 % of the optimum the exact solver proves there in 30 s (525,
// docs/exact.md), where it is 245 without them (every robot helped for 2.5).
TEST(ChargedBound, PricesBoundTheLimitedHelpOfAHundredRobots) {
  const Problem p = generateApplication(Application::D, 100, 1);
  const SolveResult plan = RaSolver().solve(p, Termination{}.timeLimit(1));
  ASSERT_EQ(plan.figures.assigned.size(), 100u);
  detail::ChargedBoundParams params;
  params.upperBound = plan.figures.cost;
  const detail::ChargedBound b = detail::chargedCostLowerBound(p, nullptr, params);
  EXPECT_LE(b.cost, plan.figures.cost + 1e-9);
  EXPECT_LE(b.cost, 525 + 1e-9);
  EXPECT_GE(b.cost, 0.98 * 525);
  EXPECT_GT(b.priceGain, 0);
  params.lagrangianIterations = 0;
  EXPECT_NEAR(detail::chargedCostLowerBound(p, nullptr, params).cost, 245, 1e-9);
  double shares = 0;
  for (double v : b.perRobot) shares += v;
  EXPECT_NEAR(shares, b.cost, 1e-6);
  std::printf("D-100: charged bound %.3f (prices add %.3f), RA's plan %.1f\n", b.cost, b.priceGain, plan.figures.cost);
}

TEST(ChargedBound, HoldsOnTheApplicationsAndLiftsBsBound) {
  struct Case {
    Application app;
    int robots;
  };
  for (const Case c : {Case{Application::A, 3}, Case{Application::A, 4}, Case{Application::B, 3},
                       Case{Application::C, 6}, Case{Application::D, 6}, Case{Application::D, 10}}) {
    const Problem p = generateApplication(c.app, c.robots, 100 + static_cast<std::uint64_t>(c.robots));
    const SolveResult optimum = WarmStartedExactSolver().solve(p, Termination{}.timeLimit(120));
    ASSERT_EQ(optimum.status, SolveStatus::Optimal) << p.team.name();
    ASSERT_EQ(optimum.figures.assigned.size(), p.team.robotCount()) << p.team.name();
    const double bound = detail::chargedCostLowerBound(p).cost;
    EXPECT_LE(bound, optimum.figures.cost + 1e-9) << p.team.name();
    std::printf("%s: charged bound %.2f, optimum %.2f, structural %.2f\n", p.team.name().c_str(), bound,
                optimum.figures.cost, completeCostLowerBound(p));
  }
  // B at 10 robots, whose flows are too many to enumerate: the bound is within 15 % of the
  // best known cost (80.3), where the structural bound is at 15.
  const Problem b10 = generateApplication(Application::B, 10, 110);
  const double bound = detail::chargedCostLowerBound(b10).cost;
  EXPECT_GT(bound, 0.85 * 80.3);
  EXPECT_LE(bound, 80.3);
  // The exact solver, whose enumeration stops there, reports it (rounded to the cost unit).
  const SolveResult r = WarmStartedExactSolver().solve(b10, Termination{}.timeLimit(10));
  ASSERT_EQ(r.figures.assigned.size(), 10u);
  EXPECT_FALSE(r.stats.extra.at("enumeration_complete").get<bool>());
  EXPECT_NEAR(r.stats.extra.at("charged_cost_bound").get<double>(), bound, 1e-9);
  EXPECT_GE(r.stats.extra.at("cost_lower_bound").get<double>(), bound - 1e-9);
  EXPECT_LE(r.stats.extra.at("cost_lower_bound").get<double>(), r.figures.cost);
  EXPECT_LT(r.stats.extra.at("gap").get<double>(), 0.2);
}

}  // namespace
}  // namespace sbcorla
