// The restricted-model heuristic of the exact solver (src/exact/restricted_flows.hpp): which
// flows a restricted model keeps, that every solution it offers is valid and better than
// the one before, and that a restriction holding every flow gives the optimum (against the
// exhaustive search of tests/support/brute_force.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "flow_model.hpp"
#include "restricted_flows.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/util/random.hpp"
#include "support/brute_force.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

double reducedCost(const detail::FlowModel& model, const std::vector<double>& penalty, RobotId r, std::size_t k,
                   std::size_t f) {
  double sum = 0;
  for (int c : model.forcedColumns(r, k, f)) sum += penalty[static_cast<std::size_t>(c)];
  return sum;
}

// A flow is identified by its root and nodes (restrictFlows copies the kept ones).
bool sameFlow(const Flow& a, const Flow& b) { return a.root == b.root && a.placed == b.placed; }

TEST(RestrictedFlows, KeepsTheFlowsOfLeastReducedCostOverAllDemandsAndEachDemandsBest) {
  const Problem p = generateApplication(Application::A, 5, 105);
  const FlowSet fs = enumerateFlows(p);
  ASSERT_TRUE(fs.complete);
  const detail::FlowModel model(p, fs);
  Rng rng(3);
  for (std::size_t perDemand : {1u, 3u, 20u, 1000u}) {
    std::vector<double> penalty(model.milp().objective.size());
    for (double& v : penalty) v = rng.chance(0.5) ? 0.0 : rng.uniform();
    const FlowSet kept = detail::restrictFlows(fs, model, penalty, perDemand);
    std::size_t demands = 0, total = 0, keptCount = 0;
    double worstKept = -1, bestDropped = std::numeric_limits<double>::infinity();
    for (RobotId r = 0; r < fs.flows.size(); ++r)
      for (std::size_t k = 0; k < fs.flows[r].size(); ++k) {
        const auto& all = fs.flows[r][k];
        if (all.empty()) continue;
        ++demands;
        total += all.size();
        keptCount += kept.flows[r][k].size();
        std::vector<double> rc(all.size());
        for (std::size_t f = 0; f < all.size(); ++f) rc[f] = reducedCost(model, penalty, r, k, f);
        const auto best = static_cast<std::size_t>(std::min_element(rc.begin(), rc.end()) - rc.begin());
        for (std::size_t f = 0; f < all.size(); ++f) {
          const bool isKept = std::any_of(kept.flows[r][k].begin(), kept.flows[r][k].end(),
                                          [&](const Flow& g) { return sameFlow(g, all[f]); });
          if (f == best) {
            EXPECT_TRUE(isKept) << "robot " << r << ": its best flow was dropped";
          } else if (isKept) {
            worstKept = std::max(worstKept, rc[f]);
          } else {
            bestDropped = std::min(bestDropped, rc[f]);
          }
        }
      }
    // Between perDemand * demands flows and that many plus one per demand (each demand's best).
    EXPECT_GE(keptCount, std::min(total, perDemand * demands));
    EXPECT_LE(keptCount, std::min(total, perDemand * demands + demands));
    EXPECT_EQ(kept.complete, keptCount == total);
    // Whatever was dropped costs at least as much as what was kept, but for demands' bests.
    EXPECT_LE(worstKept, bestDropped) << perDemand;
  }
}

// From the empty solution, restricted models (the smallest first) offer only valid, ever
// better solutions, and the one holding every flow ends at the exhaustive optimum.
TEST(RestrictedFlows, OfferValidImprovementsAndTheWholeModelGivesTheOptimum) {
  int compared = 0;
  for (int seed = 1; seed <= 30; ++seed) {
    Rng rng(static_cast<std::uint64_t>(seed) * 104729);
    test::RandomProblemOptions o;
    o.minRobots = 2;
    o.maxRobots = 4;
    const Problem p = test::randomProblem(rng, o);
    const FlowSet fs = enumerateFlows(p);
    if (!fs.complete) continue;
    std::size_t flows = 0;
    for (const auto& perRobot : fs.flows)
      for (const auto& perType : perRobot) flows += perType.size();
    if (flows > 3000) continue;  // CBC needs long on the largest; the reference too
    const auto brute = test::bruteForceOptimum(p, false, 2'000'000);
    if (!brute.exhausted) continue;
    const detail::FlowModel model(p, fs);
    std::vector<double> penalty(model.milp().objective.size());
    for (double& v : penalty) v = rng.uniform();
    std::optional<SolutionFigures> last;
    const auto offer = [&](const TeamSolution& s) {
      const ValidationReport report = validate(p, s);
      EXPECT_TRUE(report.valid()) << "seed " << seed;
      if (last) {
        EXPECT_LT(compareSolutions(report.figures, *last), 0) << "seed " << seed << ": not better";
      }
      EXPECT_GE(compareSolutions(report.figures, brute.figures), 0) << "seed " << seed << ": better than the optimum";
      last = report.figures;
      return true;
    };
    // The smallest first (they may stop before the whole, at a model CBC does not solve
    // within its time), then the whole at once, which must reach the optimum.
    const detail::RestrictedRuns runs =
        detail::solveRestricted(p, fs, model, penalty, 1, TeamSolution{}, Termination{}, offer, 1.0);
    EXPECT_GE(runs.models, 1);
    last.reset();
    const detail::RestrictedRuns whole =
        detail::solveRestricted(p, fs, model, penalty, flows, TeamSolution{}, Termination{}, offer);
    EXPECT_EQ(whole.models, 1);
    EXPECT_TRUE(whole.wholeSolved) << "seed " << seed;
    if (brute.figures.assigned.empty()) {
      EXPECT_FALSE(last) << "seed " << seed;
      continue;
    }
    ASSERT_TRUE(last) << "seed " << seed << ": nothing found, though the optimum serves robots";
    EXPECT_EQ(last->assigned.size(), brute.figures.assigned.size()) << "seed " << seed;
    EXPECT_NEAR(last->cost, brute.figures.cost, 1e-9) << "seed " << seed;
    ++compared;
  }
  std::printf("the whole restricted model reached the exhaustive optimum on %d random problems\n", compared);
  EXPECT_GE(compared, 10);
}

TEST(RestrictedFlows, RunInTheExactSolverAndBadParametersAreRejected) {
  // A at 5 robots: the bound (20.69, 21 rounded) stays below CA's 22, so restricted models
  // run after it; switched off, none does.
  const Problem a5 = generateApplication(Application::A, 5, 105);
  ExactParams off;
  off.restrictedShare = 0;
  for (const ExactParams& params : {ExactParams{}, off}) {
    const SolveResult r = WarmStartedExactSolver(params).solve(a5, Termination{}.timeLimit(5));
    ASSERT_TRUE(validate(a5, r.solution).valid());
    EXPECT_LE(r.stats.extra.at("cost_lower_bound").get<double>(), r.figures.cost);
    if (params.restrictedShare > 0) {
      EXPECT_GE(r.stats.extra.at("restricted_models").get<int>(), 1);
    } else {
      EXPECT_EQ(r.stats.extra.at("restricted_models").get<int>(), 0);
    }
  }
  // With or without them, D at 15 robots has the same proven optimum.
  const Problem d15 = generateApplication(Application::D, 15, 115);
  const SolveResult with = WarmStartedExactSolver().solve(d15, Termination{}.timeLimit(60));
  const SolveResult without = WarmStartedExactSolver(off).solve(d15, Termination{}.timeLimit(60));
  ASSERT_EQ(with.status, SolveStatus::Optimal);
  ASSERT_EQ(without.status, SolveStatus::Optimal);
  EXPECT_TRUE(validate(d15, with.solution).valid());
  EXPECT_EQ(compareSolutions(with.figures, without.figures), 0);
  EXPECT_THROW(makeSolver("exact", {{"restricted_share", 1.5}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"restricted_share", -0.5}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("exact", {{"restricted_flows", 0}}), std::invalid_argument);
  EXPECT_NO_THROW(makeSolver("exact", {{"restricted_flows", 2}, {"restricted_share", 0.5}}));
}

}  // namespace
}  // namespace sbcorla
