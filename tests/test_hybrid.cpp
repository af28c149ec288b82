// The hybrid portfolio (Figure 4.6): members run in parallel under one termination; the
// answer is valid and no worse than any member's; cancellation returns the best so far.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <optional>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/hybrid.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using test::dissertation;

void expectNoWorseThanEveryMember(const SolveResult& r) {
  for (const auto& [name, m] : r.stats.extra["members"].items()) {
    const auto assigned = m["assigned"].get<std::size_t>();
    EXPECT_GE(r.figures.assigned.size(), assigned) << name;
    if (assigned == r.figures.assigned.size() && assigned > 0) {
      EXPECT_LE(r.figures.cost, m["cost"].get<double>() + 1e-9) << name;
    }
  }
}

TEST(Hybrid, BadParametersAreRejected) {
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"ca", "simplex"}}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"hybrid"}}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", nlohmann::json::array()}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", "ca"}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"speed", 3}}), std::invalid_argument);
}

TEST(Hybrid, ValidAndNoWorseThanAnyMember) {
  std::vector<Problem> problems{dissertation()};
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    problems.push_back(generateApplication(app, 6, 2));
  for (const Problem& p : problems) {
    HybridSolver hybrid(HybridParams{{"ca", "ra", "el"}, 3, 0, ""});
    Termination t;
    t.timeLimit(2);
    const SolveResult r = hybrid.solve(p, t);
    const ValidationReport report = validate(p, r.solution);
    ASSERT_TRUE(report.valid()) << p.team.name();
    EXPECT_EQ(r.figures.assigned, report.figures.assigned);
    EXPECT_EQ(r.stats.extra["members"].size(), 3u);
    expectNoWorseThanEveryMember(r);
    if (!r.figures.assigned.empty()) {
      EXPECT_FALSE(r.stats.extra["best_from"].get<std::string>().empty());
    }
  }
}

TEST(Hybrid, ReportsTheExactMembersBoundAndGap) {
  for (Application app : {Application::A, Application::D}) {
    const Problem p = generateApplication(app, 6, 2);
    HybridSolver hybrid(HybridParams{{"ca", "ra", "exact"}, 3, 0, ""});
    const SolveResult r = hybrid.solve(p, Termination{}.timeLimit(5));
    ASSERT_TRUE(validate(p, r.solution).valid());
    ASSERT_TRUE(r.stats.extra.contains("cost_lower_bound")) << p.team.name();
    const double lower = r.stats.extra["cost_lower_bound"].get<double>(), gap = r.stats.extra["gap"].get<double>();
    EXPECT_LE(lower, r.figures.cost + 1e-9);
    for (const auto& [name, m] : r.stats.extra["members"].items())
      if (m["assigned"].get<std::size_t>() == r.figures.assigned.size()) {
        EXPECT_LE(lower, m["cost"].get<double>() + 1e-9) << name;
      }
    EXPECT_GE(gap, 0.0);
    EXPECT_NEAR(gap, (r.figures.cost - lower) / r.figures.cost, 1e-9);
    if (r.status == SolveStatus::Optimal) {
      EXPECT_NEAR(lower, r.figures.cost, 1e-6);
    }
  }
}

TEST(Hybrid, EcaJoinsWhenARepositoryIsGiven) {
  test::TempDir dir;
  const Problem p = dissertation();
  const auto repo = (dir.path() / "scs.db").string();
  openStore(repo)->storeChunks(harvestChunks(p, test::dissertationSolution(p)));
  HybridSolver hybrid(HybridParams{{"ca", "eca"}, 1, 0, ""}, openStore(repo, StoreAccess::ReadOnly));
  Termination t;
  t.timeLimit(2);
  const SolveResult r = hybrid.solve(p, t);
  EXPECT_TRUE(r.stats.extra["members"].contains("eca"));
  EXPECT_TRUE(validate(p, r.solution).valid());
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);  // ECA rebuilds the optimum from these chunks; CA gives 18.5
  EXPECT_EQ(r.stats.extra["best_from"], "eca");
  expectNoWorseThanEveryMember(r);
  // Without a store ECA simply does not take part.
  HybridSolver without(HybridParams{{"ca", "eca"}, 1, 0, ""});
  const SolveResult w = without.solve(p, Termination{}.timeLimit(1));
  EXPECT_FALSE(w.stats.extra["members"].contains("eca"));
}

// The caller cancels from another thread (a member's, in the progress callback) once a
// first solution exists: the portfolio stops and returns a solution at least as good.
TEST(Hybrid, CancellationFromAnotherThreadReturnsTheBestSoFar) {
  const Problem p = generateApplication(Application::A, 8, 1);
  std::atomic<bool> cancel{false};
  HybridSolver hybrid(HybridParams{{"ca", "ra", "el"}, 1, 0, ""});
  Termination t;  // no time limit: only the cancellation ends the members
  t.cancelOn(&cancel);
  std::mutex mutex;
  std::optional<SolutionFigures> first;
  const SolveResult r = hybrid.solve(p, t, [&](const ProgressEvent& e) {
    if (!e.best || e.best->assigned.empty()) return;
    const std::lock_guard lock(mutex);
    if (!first) first = *e.best;
    cancel.store(true);
  });
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(r.stats.stoppedBy, StopReason::Cancelled);
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << test::dump(report);
  EXPECT_EQ(report.figures.assigned, r.figures.assigned);
  ASSERT_FALSE(r.figures.assigned.empty());
  EXPECT_LE(compareSolutions(r.figures, *first), 0) << "worse than the first solution reported";
  expectNoWorseThanEveryMember(r);
}

TEST(HybridCli, IsTheDefaultAlgorithm) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto out = (dir.path() / "h.json").string();
  const auto r =
      test::runCli({"solve", "--team", team, "--task", task, "--time-limit", "1", "--out", out, "--progress"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("hybrid: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("best from "), std::string::npos) << r.out;
  // Improvements name their source (which member is first depends on the scheduling).
  bool named = false;
  for (const char* member : {"ca", "ra", "sensors", "el", "exact"})
    named = named || r.err.find(std::string("] ") + member + ": ") != std::string::npos;
  EXPECT_TRUE(named) << r.err;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
}

}  // namespace
}  // namespace sbcorla
