// The Lagrangian bound of the exact solver (src/exact/lagrangian_bound.hpp): a bound by
// weak duality whatever its multipliers, close to the LP optimum once they have settled,
// and, through the flows it removes, never in the way of the optimum (test_exact compares
// the exact solver, which runs it by default, with an exhaustive search).

#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "cost_unit.hpp"
#include "flow_model.hpp"
#include "flow_rounding.hpp"
#include "lagrangian_bound.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/util/random.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

using detail::LagrangianOptions;
using detail::Milp;

constexpr double kInf = 1e30;

// Three demands on a triangle of resources A, B, C (cost 1 each): demand 1 takes A or B,
// demand 2 B or C, demand 3 C or A. Every demand must be served (its cover column is fixed
// at 1, cost 0). Integer optimum 2 (two resources serve all three); the LP pays half of
// each resource: 1.5. With the convexity rows kept, the Lagrangian dual equals the LP.
struct Triangle {
  Milp m;
  std::vector<int> convexity;
  std::vector<char> fixed;
  Triangle() {
    const int a = m.column(1), b = m.column(1), c = m.column(1);
    const int resource[3][2] = {{a, b}, {b, c}, {c, a}};
    for (const auto& pair : resource) {
      const int served = m.column(0), first = m.column(0), second = m.column(0);
      fixed.resize(m.objective.size(), 0);
      fixed[static_cast<std::size_t>(served)] = 1;
      convexity.push_back(static_cast<int>(m.rows.size()));
      m.row({{first, 1}, {second, 1}}, -kInf, 1);
      m.row({{served, 1}, {first, -1}, {second, -1}}, -kInf, 0);
      m.row({{first, 1}, {pair[0], -1}}, -kInf, 0);
      m.row({{second, 1}, {pair[1], -1}}, -kInf, 0);
    }
    fixed.resize(m.objective.size(), 0);
  }
  [[nodiscard]] LagrangianOptions options(double upper) const {
    LagrangianOptions o;
    o.convexityRows = convexity;
    o.fixedOne = fixed;
    o.upperBound = upper;
    return o;
  }
};

TEST(Lagrangian, ReachesTheLpOptimumOfAHandWorkedModelAndNeverExceedsIt) {
  const Triangle t;
  const auto r = detail::lagrangianBound(t.m, t.options(2.0));
  ASSERT_TRUE(r.found);
  EXPECT_LE(r.bound, 1.5 + 1e-9);  // weak duality: never above the LP optimum
  EXPECT_GE(r.bound, 1.5 - 1e-3);
  ASSERT_EQ(r.penalty.size(), t.m.objective.size());
  for (double p : r.penalty) EXPECT_GE(p, -1e-9);
}

TEST(Lagrangian, AnyMultipliersGiveABound) {
  const Triangle t;
  for (double start : {0.0, 0.3, 1.0, 5.0}) {
    LagrangianOptions o = t.options(2.0);
    o.initial.assign(t.m.rows.size(), start);
    for (int iterations : {1, 2, 10, 1000}) {
      o.maxIterations = iterations;
      EXPECT_LE(detail::lagrangianBound(t.m, o).bound, 1.5 + 1e-9) << start << " " << iterations;
    }
  }
}

TEST(Lagrangian, StopsAtTheKnownSolutionWhenItIsOptimal) {
  // Resource A alone serves every demand here: the bound meets the known cost 1.
  Milp m;
  const int a = m.column(1), b = m.column(2);
  std::vector<int> convexity;
  for (int d = 0; d < 2; ++d) {
    const int served = m.column(0), viaA = m.column(0), viaB = m.column(0);
    convexity.push_back(static_cast<int>(m.rows.size()));
    m.row({{viaA, 1}, {viaB, 1}}, -kInf, 1);
    m.row({{served, 1}, {viaA, -1}, {viaB, -1}}, -kInf, 0);
    m.row({{viaA, 1}, {a, -1}}, -kInf, 0);
    m.row({{viaB, 1}, {b, -1}}, -kInf, 0);
  }
  LagrangianOptions o;
  o.convexityRows = convexity;
  o.fixedOne.assign(m.objective.size(), 0);
  o.fixedOne[2] = o.fixedOne[5] = 1;
  o.upperBound = 1;
  const auto r = detail::lagrangianBound(m, o);
  EXPECT_NEAR(r.bound, 1.0, 1e-6);
  EXPECT_LT(r.iterations, 5000);
}

TEST(Lagrangian, BoundsTheExactSolversLp) {
  // Application A at 5 robots: the LP optimum (20.6875) is below the optimum (22). A wide
  // gap lets CBC stop at once: the root LP is solved before it, the bound runs to the end.
  const Problem p = generateApplication(Application::A, 5, 105);
  ExactParams lpOnly;
  lpOnly.lagrangianShare = 0;
  lpOnly.gap = 0.5;
  ExactParams withBound;
  withBound.gap = 0.5;
  const Termination budget = Termination{}.timeLimit(120);
  const SolveResult lp = WarmStartedExactSolver(lpOnly).solve(p, budget);
  const SolveResult lagrangian = WarmStartedExactSolver(withBound).solve(p, budget);
  for (const SolveResult* r : {&lp, &lagrangian}) {
    ASSERT_EQ(r->figures.assigned.size(), 5u);
    EXPECT_TRUE(validate(p, r->solution).valid());
  }
  const double root = lp.stats.extra.at("root_lp_cost_bound").get<double>();
  const double bound = lagrangian.stats.extra.at("lagrangian_cost_bound").get<double>();
  EXPECT_LE(bound, root + 1e-6);
  EXPECT_GE(bound, root - 0.01 * root);  // settled within 1% of the LP
  EXPECT_LE(root, lp.figures.cost + 1e-9);
  EXPECT_LE(lagrangian.stats.extra.at("cost_lower_bound").get<double>(), lagrangian.figures.cost + 1e-9);
  // CA's start is optimal here: the bound is close enough to prove some flows useless.
  EXPECT_GT(lagrangian.stats.extra.at("flows_fixed").get<std::size_t>(), 0u);
}

// The rounding heuristic: whatever the trust it is given, the flows it chooses make a valid
// solution together; trusting an optimal solution's flows gives that optimum back.
TEST(FlowRounding, AnyTrustGivesAValidSolutionAndTheOptimumsFlowsGiveTheOptimum) {
  std::vector<Problem> problems{generateApplication(Application::A, 5, 105), generateApplication(Application::B, 3, 1),
                                generateApplication(Application::D, 6, 2)};
  Rng rng(11);
  for (int i = 0; i < 12; ++i) problems.push_back(test::randomProblem(rng));
  int withRobots = 0, optima = 0;
  for (const Problem& p : problems) {
    const FlowSet fs = enumerateFlows(p);
    if (!fs.complete) continue;
    const detail::FlowModel model(p, fs);
    const std::size_t columns = model.milp().objective.size();
    for (int draw = 0; draw < 5; ++draw) {
      std::vector<double> trust(columns), tie(columns);
      for (std::size_t c = 0; c < columns; ++c) {
        trust[c] = rng.chance(0.3) ? rng.uniform() : 0.0;
        tie[c] = rng.uniform();
      }
      const auto chosen = detail::roundFlows(p, fs, model, trust, tie);
      const auto cols = model.columnsOf(chosen);
      ASSERT_TRUE(cols) << p.team.name() << ": the chosen flows break a row";
      const TeamSolution s = model.extract(cols->first);
      const ValidationReport report = validate(p, s);
      ASSERT_TRUE(report.valid()) << p.team.name();
      if (!report.figures.assigned.empty()) ++withRobots;
    }
    // Trusting exactly the flows of a proven optimum.
    const SolveResult optimum = WarmStartedExactSolver().solve(p, Termination{}.timeLimit(3));
    if (optimum.status != SolveStatus::Optimal) continue;
    ++optima;
    FlowSet withOptimum = fs;
    const auto optimal = addSolutionFlows(withOptimum, p, optimum.solution);
    const detail::FlowModel m2(p, withOptimum);
    std::vector<double> trust(m2.milp().objective.size(), 0.0), tie(trust.size(), 0.0);
    for (RobotId r = 0; r < optimal.size(); ++r)
      for (std::size_t k = 0; k < optimal[r].size(); ++k)
        if (optimal[r][k] >= 0)
          trust[static_cast<std::size_t>(m2.flowColumn(r, k, static_cast<std::size_t>(optimal[r][k])))] = 1;
    const auto cols = m2.columnsOf(detail::roundFlows(p, withOptimum, m2, trust, tie));
    ASSERT_TRUE(cols);
    const ValidationReport report = validate(p, m2.extract(cols->first));
    ASSERT_TRUE(report.valid());
    EXPECT_EQ(report.figures.assigned, optimum.figures.assigned) << p.team.name();
    EXPECT_NEAR(report.figures.cost, optimum.figures.cost, 1e-9) << p.team.name();
  }
  EXPECT_GT(withRobots, 20);
  std::printf("rounding the flows of %d proven optima gave them back\n", optima);
  EXPECT_GE(optima, 5);
}

// Bounds are rounded up to the unit every cost is a multiple of (cost_unit.hpp).
TEST(CostUnit, IsTheLargestCommonDivisorOfTheCostsAndRoundsBoundsUp) {
  // A's and C's costs are halves; B has 0.3 (ps_status_contact), D 0.4 and 1.2.
  EXPECT_DOUBLE_EQ(detail::costUnit(generateApplication(Application::A, 5, 1).team), 0.5);
  EXPECT_DOUBLE_EQ(detail::costUnit(generateApplication(Application::B, 5, 1).team), 0.1);
  EXPECT_DOUBLE_EQ(detail::costUnit(generateApplication(Application::C, 5, 1).team), 0.5);
  EXPECT_DOUBLE_EQ(detail::costUnit(generateApplication(Application::D, 5, 1).team), 0.1);
  Team team;
  team.addSensor({"s1", 0.3});
  team.addSensor({"s2", 0.5});
  EXPECT_NEAR(detail::costUnit(team), 0.1, 1e-12);
  team.addSensor({"s3", 1.0 / 3.0});
  EXPECT_EQ(detail::costUnit(team), 0.0);  // no unit: bounds stay as they are
  EXPECT_EQ(detail::roundUpToUnit(40.85, 0.0), 40.85);
  EXPECT_DOUBLE_EQ(detail::roundUpToUnit(40.85, 0.5), 41.0);
  EXPECT_DOUBLE_EQ(detail::roundUpToUnit(41.0, 0.5), 41.0);
  EXPECT_DOUBLE_EQ(detail::roundUpToUnit(41.0 - 1e-12, 0.5), 41.0);  // a rounding error, not a lower bound
  EXPECT_DOUBLE_EQ(detail::roundUpToUnit(41.01, 0.5), 41.5);
  EXPECT_DOUBLE_EQ(detail::roundUpToUnit(0.21, 0.1), 0.3);
}

TEST(Lagrangian, BadParametersAreRejected) {
  ExactParams e;
  e.lagrangianShare = 1.5;
  EXPECT_THROW(WarmStartedExactSolver{e}, std::invalid_argument);
  e.lagrangianShare = -0.1;
  EXPECT_THROW(WarmStartedExactSolver{e}, std::invalid_argument);
}

}  // namespace
}  // namespace sbcorla
