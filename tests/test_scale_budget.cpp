// The size estimates and the memory budget at thousands of robots: what does not fit is
// known before it is built, skipped and said so, and every answer is still a valid plan.
// No test here asserts a wall-clock time.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string_view>
#include <unordered_set>

#include "../src/search/sensor_moves.hpp"
#include "sbcorla/evolve/el_estimate.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/exact/flow_enumeration.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/memory.hpp"

using namespace sbcorla;

namespace {

const Problem& tenThousand() {
  static const Problem p = generateApplication(Application::A, 10000, 1);
  return p;
}

void expectValid(const Problem& p, const SolveResult& r) {
  const ValidationReport report = validate(p, r.solution);
  EXPECT_TRUE(report.valid()) << (report.valid() ? "" : report.violations.front().message);
}

}  // namespace

TEST(ScaleBudget, ElEstimateAtTenThousandRobotsSaysSkipWithoutBuilding) {
  const ElEstimate e = estimateEl(tenThousand(), 1);
  // Two channels of n(n-1) links each: about 2e8 connections.
  EXPECT_GT(e.connections, 100'000'000u);
  ResourceBudget budget;
  budget.seconds = 10;
  budget.bytes = std::uint64_t{4} << 30;
  const auto why = elMisfit(e, 500, budget);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("population of 500"), std::string::npos) << *why;
  EXPECT_EQ(e.fittingPopulation(500, budget), 0u);  // not even two individuals fit
  // The solver says so too, through the registry (as the portfolio asks it).
  const auto el = makeSolver("el", {{"threads", 1}});
  EXPECT_TRUE(el->cannotFit(tenThousand(), budget).has_value());
}

TEST(ScaleBudget, ElEstimateFitsASmallTeam) {
  const Problem p = generateApplication(Application::A, 10, 1);
  ResourceBudget budget;
  budget.seconds = 10;
  budget.bytes = std::uint64_t{1} << 30;
  EXPECT_FALSE(elMisfit(estimateEl(p, 2), 500, budget).has_value());
  EXPECT_EQ(estimateEl(p, 2).fittingPopulation(500, budget), 500u);
}

TEST(ScaleBudget, ElWhosePopulationCannotFitShrinksItAndSaysSo) {
  const Problem p = generateApplication(Application::A, 200, 1);
  const ElEstimate e = estimateEl(p, 1);
  // Memory for the space and some individuals beyond what the process holds now (with a
  // slack that allocators such as ASan's, which hold freed blocks back, need), and a
  // population four times what that room holds.
  constexpr std::uint64_t kSlack = 16u << 20;
  const std::uint64_t room = kSlack + 10 * e.genomeBytes;
  const std::uint64_t bytes = residentMemoryBytes() + e.spaceBytes + room;
  Termination t;
  t.memoryLimit(static_cast<std::uint64_t>(static_cast<double>(bytes) / Termination::kPressureShare) + 1);
  t.iterationLimit(2);
  ElParams params;
  const int population = static_cast<int>(std::min<std::uint64_t>(4 * (room / e.genomeBytes), 20000));
  params.population = population;
  params.generations = 1;
  params.threads = 1;
  ElSolver el(params);
  const SolveResult r = el.solve(p, t);
  expectValid(p, r);
  ASSERT_TRUE(r.stats.extra.contains("population_limited")) << r.stats.toJson().dump();
  EXPECT_LT(r.stats.extra["population"].get<int>(), population);
}

TEST(ScaleBudget, ElWithNoRoomIsSkippedAndReturnsTheEmptyPlan) {
  const Problem p = generateApplication(Application::A, 200, 1);
  Termination t;
  t.memoryLimit(1);  // nothing fits
  ElParams params;
  params.threads = 1;
  ElSolver el(params);
  const SolveResult r = el.solve(p, t);
  expectValid(p, r);
  ASSERT_EQ(r.stats.skipped.size(), 1u);
  EXPECT_EQ(r.stats.skipped.front().rfind("el: ", 0), 0u);
  EXPECT_TRUE(r.solution.empty());
  EXPECT_TRUE(r.stats.toJson().contains("skipped"));
}

TEST(ScaleBudget, FlowProbeSaysSkipForABigTeamWithoutEnumeratingIt) {
  FlowLimits limits;
  limits.probeOnly = true;
  limits.probeAbove = 100;
  limits.total = 1000;  // far fewer placed nodes than 2,000 robots need
  const Problem p = generateApplication(Application::A, 2000, 1);
  Termination t;
  t.timeLimit(1);  // the probe's 16 robots get 16/2000 of it
  const FlowSet probe = enumerateFlows(p, limits, &t);
  EXPECT_FALSE(probe.skipped.empty());
  EXPECT_FALSE(probe.complete);
  std::size_t robotsWithFlows = 0;
  for (const auto& perRobot : probe.flows)
    robotsWithFlows += std::any_of(perRobot.begin(), perRobot.end(), [](const auto& f) { return !f.empty(); });
  EXPECT_LE(robotsWithFlows, limits.probeRobots);
}

TEST(ScaleBudget, SmallTeamsAreNotProbed) {
  const Problem p = generateApplication(Application::A, 10, 1);
  FlowLimits limits;
  limits.probeOnly = true;
  EXPECT_TRUE(enumerateFlows(p, limits).skipped.empty());
  ExactSolver exact(ExactParams{});
  EXPECT_FALSE(exact.cannotFit(p, {}).has_value());
}

TEST(ScaleBudget, ExactWhoseEnumerationCannotFitSaysSoAndStillAnswers) {
  const Problem p = generateApplication(Application::A, 300, 1);
  ExactParams params;
  params.limits.probeAbove = 100;
  params.limits.total = 50;  // the probe's robots alone pass it
  ExactSolver exact(params);
  Termination t;
  t.timeLimit(2);
  const SolveResult r = exact.solve(p, t);
  expectValid(p, r);
  EXPECT_EQ(r.stats.extra["enumeration_complete"], false);
  ASSERT_EQ(r.stats.skipped.size(), 1u);
  EXPECT_NE(r.stats.skipped.front().find("flow enumeration"), std::string::npos) << r.stats.skipped.front();
  EXPECT_TRUE(exact.cannotFit(p, {}).has_value());
}

TEST(ScaleBudget, HybridWithATinyMemoryLimitSkipsWhatCannotFitAndStaysValid) {
  const Problem p = generateApplication(Application::A, 200, 1);
  auto hybrid = makeSolver("hybrid", {{"members", {"ca", "el"}}});
  Termination t;
  t.memoryLimit(1);  // every estimate says no; CA says nothing and runs until memory stops it
  const SolveResult r = hybrid->solve(p, t);
  expectValid(p, r);
  const auto& members = r.stats.extra["members"];
  EXPECT_EQ(members["el"]["status"], "skipped");
  ASSERT_FALSE(r.stats.skipped.empty());
  EXPECT_EQ(r.stats.skipped.front().rfind("el: ", 0), 0u);
}

TEST(ScaleBudget, SensorMovesListEveryNeighbourOnceInBothModes) {
  for (const std::size_t units : {40u, 2100u}) {  // 2,100 units of one kind: past kListedSwaps
    std::vector<char> on(units, 0);
    std::vector<std::uint32_t> kinds(units, 0);
    for (std::size_t u = 0; u < units; u += 2) on[u] = 1;
    const std::size_t half = units / 2;
    const std::size_t expected = half + half * half + half;  // drops, swaps, adds
    ASSERT_EQ(half * half > detail::SensorMoves::kListedSwaps, units == 2100u);
    Rng rng(7);
    detail::SensorMoves moves(on, kinds, rng);
    std::unordered_set<std::size_t> seen;  // hashes: a million sets of 2,100 bytes do not fit a test
    std::size_t count = 0;
    while (const auto next = moves.next()) {
      ++count;
      seen.insert(std::hash<std::string_view>{}(std::string_view(next->data(), next->size())));
      if (count > expected) break;
    }
    EXPECT_EQ(count, expected);
    EXPECT_EQ(seen.size(), expected);
  }
}

TEST(ScaleBudget, ASolverCancelledAtTheKthPollOfEachPhaseReturnsAValidPlan) {
  const Problem p = generateApplication(Application::B, 60, 1);
  for (const char* algo : {"exact", "el", "sensors", "hybrid"})
    for (const int k : {1, 10, 100, 1000}) {
      std::atomic<int> polls{0};
      Termination t;
      t.stopWhen([&] { return polls.fetch_add(1) + 1 >= k; });
      const SolveResult r = makeSolver(algo)->solve(p, t);
      SCOPED_TRACE(std::string(algo) + " at poll " + std::to_string(k));
      expectValid(p, r);
    }
}
