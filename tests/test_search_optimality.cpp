// CA and RA against the exhaustive optimum (tests/support/brute_force.hpp) on small random
// problems: never invalid, never better than the optimum (which would mean a bug in one of
// them), complete exactly when the optimum is where CA's greedy cannot go wrong.

#include <gtest/gtest.h>

#include <cstdio>

#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "support/brute_force.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

/// The same problem without communication schemas, every robot with every sensor: robots
/// cannot help each other and each can serve itself.
Problem selfSufficient(const Problem& p) {
  Team t;
  std::vector<SensorId> all;
  for (const auto& s : p.team.sensors()) all.push_back(t.addSensor(s));
  for (const auto& ty : p.team.infoTypes()) t.addInfoType(ty);
  for (const auto& sc : p.team.schemas())
    if (!sc.isCommunication()) t.addSchema(sc);
  for (const auto& r : p.team.robots()) t.addRobot({r.id, all, "", ""});
  t.setLimits(p.team.limits());
  return Problem{std::move(t), p.task};
}

struct Tally {
  int compared = 0, optimal = 0, bothNone = 0, caMissed = 0;
};

void compare(const Problem& p, Tally& tally, bool mustBeOptimal, int seed) {
  const auto exact = test::bruteForceOptimum(p, /*requireComplete=*/true, 1'000'000);
  if (!exact.exhausted) return;  // too big for the reference: no verdict
  const auto ca = CaSolver().solve(p, Termination());
  ASSERT_EQ(ca.stats.stoppedBy, StopReason::Completed) << "seed " << seed;
  ASSERT_TRUE(validate(p, ca.solution).valid()) << "seed " << seed;
  RaParams rp;
  rp.seed = static_cast<std::uint64_t>(seed);
  rp.trials = 200;
  const auto ra = RaSolver(rp).solve(p, Termination());
  ASSERT_TRUE(validate(p, ra.solution).valid()) << "seed " << seed;
  ++tally.compared;
  if (!exact.best) {
    // No complete solution exists: neither heuristic may claim one.
    EXPECT_TRUE(ca.solution.empty()) << "seed " << seed;
    EXPECT_TRUE(ra.solution.empty()) << "seed " << seed;
    ++tally.bothNone;
    return;
  }
  for (const auto* r : {&ca, &ra}) {
    if (r->solution.empty()) continue;
    EXPECT_TRUE(r->figures.complete);
    EXPECT_GE(r->figures.cost, exact.figures.cost - 1e-9) << "seed " << seed << ": better than the optimum";
  }
  if (ca.solution.empty()) {
    ++tally.caMissed;
  } else if (std::abs(ca.figures.cost - exact.figures.cost) < 1e-9) {
    ++tally.optimal;
  }
  if (mustBeOptimal) {
    ASSERT_FALSE(ca.solution.empty()) << "seed " << seed;
    EXPECT_NEAR(ca.figures.cost, exact.figures.cost, 1e-9) << "seed " << seed;
  }
}

TEST(SearchOptimality, NeverInvalidNeverBetterThanTheOptimum) {
  Tally tally;
  for (int seed = 1; seed <= 40; ++seed) {
    const Problem p = test::randomProblem(static_cast<std::uint64_t>(seed) * 104729, 3, 4);
    compare(p, tally, false, seed);
  }
  std::printf("compared %d: CA optimal %d, no complete solution %d, CA found none where one exists %d\n",
              tally.compared, tally.optimal, tally.bothNone, tally.caMissed);
  EXPECT_GE(tally.compared, 25);
}

TEST(SearchOptimality, WithoutHelpCaIsOptimal) {
  // Robots that cannot communicate are independent: CA's per-robot cheapest choice is the
  // optimum, whatever the ordering (docs/search.md).
  Tally tally;
  for (int seed = 1; seed <= 30; ++seed) {
    const Problem p = selfSufficient(test::randomProblem(static_cast<std::uint64_t>(seed) * 7727, 3, 4));
    compare(p, tally, true, seed);
  }
  std::printf("compared %d without communication: CA optimal %d, infeasible %d\n", tally.compared, tally.optimal,
              tally.bothNone);
  EXPECT_GE(tally.compared, 25);
  EXPECT_GE(tally.optimal, 20);  // the class is not vacuous
}

}  // namespace
}  // namespace sbcorla
