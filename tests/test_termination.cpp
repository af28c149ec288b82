// Termination (search/termination.hpp): limits, cancellation and children that stop with
// their parent; Incumbent (search/incumbent.hpp): the best-so-far bookkeeping every search uses.

#include <gtest/gtest.h>

#include <atomic>
#include <limits>
#include <vector>

#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/search/solver.hpp"
#include "sbcorla/search/termination.hpp"
#include "support/fixtures.hpp"

namespace sbcorla {
namespace {

TEST(Termination, NothingSetMeansRunToCompletion) {
  const Termination t;
  EXPECT_FALSE(t.check(1u << 30).has_value());
  EXPECT_FALSE(t.remainingSeconds().has_value());
  EXPECT_FALSE(t.cancelled());
}

TEST(Termination, EachCriterionStopsWithItsReason) {
  std::atomic<bool> flag{false};
  Termination t;
  t.iterationLimit(5).cancelOn(&flag);
  EXPECT_FALSE(t.check(4).has_value());
  EXPECT_EQ(t.check(5), StopReason::IterationLimit);
  flag.store(true);
  EXPECT_EQ(t.check(0), StopReason::Cancelled);  // cancellation comes first
  EXPECT_EQ(Termination{}.timeLimit(0).check(0), StopReason::TimeLimit);
  EXPECT_THROW(Termination{}.timeLimit(-1), std::invalid_argument);
  EXPECT_THROW(Termination{}.timeLimit(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(Termination, AChildStopsWhenItsParentIsCancelledOrOutOfTime) {
  std::atomic<bool> parentFlag{false};
  Termination parent;
  parent.cancelOn(&parentFlag);
  const Termination child = parent.child();
  const Termination grandchild = child.child();
  EXPECT_FALSE(grandchild.check(0).has_value());
  parentFlag.store(true);  // no thread in between: the child sees it at its next check
  EXPECT_EQ(child.check(0), StopReason::Cancelled);
  EXPECT_EQ(grandchild.check(0), StopReason::Cancelled);
  EXPECT_TRUE(grandchild.cancelled());

  Termination expired;
  expired.timeLimit(0);
  EXPECT_EQ(expired.child().check(0), StopReason::TimeLimit);
}

TEST(Termination, AChildsOwnFlagAndBudgetDoNotStopItsParent) {
  Termination parent;
  parent.iterationLimit(5);
  std::atomic<bool> childFlag{true};
  Termination child = parent.child();
  EXPECT_FALSE(child.check(100).has_value()) << "the parent's budget counts the parent's work, not the child's";
  child.iterationLimit(3);
  EXPECT_EQ(child.check(3), StopReason::IterationLimit);
  child.cancelOn(&childFlag);
  EXPECT_EQ(child.check(0), StopReason::Cancelled);
  EXPECT_FALSE(parent.check(0).has_value());
}

TEST(Termination, AChildTakesAShareOfWhatIsLeft) {
  Termination parent;
  parent.timeLimit(1000);
  const Termination half = parent.child(0.5);
  ASSERT_TRUE(half.remainingSeconds().has_value());
  EXPECT_LE(*half.remainingSeconds(), 500.0);
  EXPECT_GT(*half.remainingSeconds(), 400.0);
  EXPECT_EQ(parent.child(0).check(0), StopReason::TimeLimit);
  // A child's own limit never outlives its parent's.
  Termination longer = parent.child();
  longer.timeLimit(5000);
  EXPECT_LE(*longer.remainingSeconds(), 1000.0);
  EXPECT_FALSE(Termination{}.child(0.5).remainingSeconds().has_value());
  EXPECT_THROW(static_cast<void>(parent.child(1.5)), std::invalid_argument);
}

TEST(Termination, ASearchUnderACancelledChildReturnsItsBest) {
  // CA under a child whose parent is cancelled at its first solution: it stops at the
  // next ordering and keeps that solution.
  const Problem p = test::dissertation();
  std::atomic<bool> cancel{false};
  Termination parent;
  parent.cancelOn(&cancel);
  const Termination child = parent.child();
  const SolveResult r = CaSolver().solve(p, child, [&](const ProgressEvent& e) {
    if (e.improved) cancel.store(true);
  });
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled);
  EXPECT_LT(r.stats.iterations, 120u) << "all 5! orderings ran: the cancellation did not reach CA";
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_TRUE(r.figures.complete);
}

TEST(Incumbent, KeepsTheBestInTheOrderOfSolutionsAndReportsImprovements) {
  const Problem p = test::dissertation();
  const Termination t;
  std::vector<double> reported;
  Incumbent best(p, t, [&](const ProgressEvent& e) {
    if (e.improved) reported.push_back(e.best->cost);
  });
  EXPECT_FALSE(best.offer(TeamSolution{})) << "a solution serving no robot is never taken";
  EXPECT_FALSE(best.has());
  const TeamSolution optimum = test::dissertationSolution(p);
  const TeamSolution ca = CaSolver().solve(p, t).solution;  // 18.5, the optimum is 17
  EXPECT_TRUE(best.offer(ca));
  EXPECT_FALSE(best.offer(ca)) << "a tie is not an improvement";
  EXPECT_TRUE(best.offer(optimum));
  EXPECT_FALSE(best.offer(ca));
  EXPECT_NEAR(best.figures().cost, 17.0, 1e-9);
  EXPECT_EQ(reported, (std::vector<double>{18.5, 17.0}));
  EXPECT_EQ(best.stats().improvements, 2u);
  EXPECT_GE(best.stats().firstSolutionSeconds, 0.0);
  EXPECT_GE(best.stats().bestSolutionSeconds, best.stats().firstSolutionSeconds);
  const SolveResult r = best.result(SolveStatus::Infeasible, StopReason::Completed);
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);

  const Incumbent none(p, t);
  EXPECT_EQ(none.result(SolveStatus::Infeasible, StopReason::Completed).status, SolveStatus::Infeasible);
  EXPECT_EQ(none.result(SolveStatus::Timeout, StopReason::TimeLimit).stats.stoppedBy, StopReason::TimeLimit);
  EXPECT_LT(none.stats().firstSolutionSeconds, 0.0);
}

}  // namespace
}  // namespace sbcorla

namespace sbcorla {
namespace {

TEST(RelativeGap, ABoundWithinRoundingOfTheCostIsNoGap) {
  // An A-like team of 10: the exact solver ended at the optimum with a gap of 1.8e-16, as
  // the bound and the cost were sums of decimal fractions taken in different orders.
  SolutionFigures f;
  f.assigned = {0, 1, 2};
  f.cost = 0.1 + 0.2 + 41.7;  // 42.00000000000001
  SolutionBound b;
  b.assignedUpper = 3;
  b.costLower = 41.7 + 0.2 + 0.1;
  EXPECT_EQ(relativeGap(f, b), 0.0);
  b.costLower = 42 - 42e-9 * 0.9;  // within 1e-9 of the cost: equal, as docs/model.md 3.7 says
  EXPECT_EQ(relativeGap(f, b), 0.0);
  b.costLower = 41.5;
  EXPECT_NEAR(*relativeGap(f, b), 0.5 / 42, 1e-12);
  b.assignedUpper = 4;  // a bound that allows more robots says nothing of the cost
  EXPECT_FALSE(relativeGap(f, b).has_value());
}

}  // namespace
}  // namespace sbcorla
