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
  int partial = 0, partialAsMany = 0;  // no complete solution, some robot servable; CA serves as many as the optimum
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
    // No complete solution exists: neither heuristic may claim one, and what they serve
    // instead (the best partial solution they met) is never better than the partial optimum.
    const auto partial = test::bruteForceOptimum(p, /*requireComplete=*/false, 1'000'000);
    for (const auto* r : {&ca, &ra}) {
      EXPECT_FALSE(r->figures.complete) << "seed " << seed;
      if (partial.exhausted) {
        EXPECT_GE(compareSolutions(r->figures, partial.figures), 0) << "seed " << seed;
      }
    }
    // CA tries every ordering and goes on past a robot it cannot serve: whenever some robot
    // can be served, it serves one.
    if (partial.exhausted && !partial.figures.assigned.empty()) {
      EXPECT_FALSE(ca.figures.assigned.empty()) << "seed " << seed;
      if (ca.figures.assigned.size() == partial.figures.assigned.size()) ++tally.partialAsMany;
      ++tally.partial;
    }
    ++tally.bothNone;
    return;
  }
  for (const auto* r : {&ca, &ra}) {
    // Short of a complete solution, a partial one (fewer robots served) is never better.
    EXPECT_GE(compareSolutions(r->figures, exact.figures), 0) << "seed " << seed;
    if (!r->figures.complete) continue;
    EXPECT_GE(r->figures.cost, exact.figures.cost - 1e-9) << "seed " << seed << ": better than the optimum";
  }
  if (!ca.figures.complete) {
    ++tally.caMissed;
  } else if (std::abs(ca.figures.cost - exact.figures.cost) < 1e-9) {
    ++tally.optimal;
  }
  if (mustBeOptimal) {
    ASSERT_TRUE(ca.figures.complete) << "seed " << seed;
    EXPECT_NEAR(ca.figures.cost, exact.figures.cost, 1e-9) << "seed " << seed;
  }
}

TEST(SearchOptimality, NeverInvalidNeverBetterThanTheOptimum) {
  Tally tally;
  for (int seed = 1; seed <= 40; ++seed) {
    const Problem p = test::randomProblem(static_cast<std::uint64_t>(seed) * 104729, 3, 4);
    compare(p, tally, false, seed);
  }
  std::printf(
      "compared %d: CA optimal %d, no complete solution %d (CA serves as many robots as the partial optimum in %d "
      "of %d), CA found none where one exists %d\n",
      tally.compared, tally.optimal, tally.bothNone, tally.partialAsMany, tally.partial, tally.caMissed);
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
