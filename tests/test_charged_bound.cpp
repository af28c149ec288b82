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
#include "sbcorla/util/random.hpp"
#include "support/brute_force.hpp"
#include "support/random_problem.hpp"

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
