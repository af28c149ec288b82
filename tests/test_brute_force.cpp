// The exhaustive reference optimiser (tests/support/brute_force.hpp): hand-computed optima
// of the conformance teams and of the dissertation's example, and properties against
// random valid solutions of random problems.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "support/brute_force.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

using test::bruteForceOptimum;
using test::BruteForceResult;

Problem conformance(const std::string& team) {
  return readProblem(test::conformanceDir() / team, test::conformanceDir() / "task.yaml");
}

std::string dump(const Problem& p, const TeamSolution& s) {
  std::string out;
  for (std::uint32_t i = 0; i < s.nodes.size(); ++i) out += "  " + s.describe(p.team, i) + "\n";
  for (const auto& e : s.edges)
    out += "  " + s.name(p.team, e.from) + " -> " + s.name(p.team, e.to) + " " + p.team.infoType(e.info).name + "\n";
  return out;
}

std::vector<std::string> names(const Problem& p, const std::vector<RobotId>& robots) {
  std::vector<std::string> out;
  for (RobotId r : robots) out.push_back(p.team.robot(r).id);
  return out;
}

/// The result has a best solution that validates, with the figures it reports.
void expectSound(const Problem& p, const BruteForceResult& r) {
  EXPECT_TRUE(r.exhausted);
  EXPECT_EQ(r.rejected, 0u) << "the search built a graph the validator refuses";
  ASSERT_TRUE(r.best.has_value());
  const ValidationReport report = validate(p, *r.best);
  EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations[0].message) << "\n"
                              << dump(p, *r.best);
  EXPECT_EQ(compareSolutions(report.figures, r.figures), 0);
  EXPECT_EQ(report.figures.assigned, r.figures.assigned);
}

// Spec team (r1 comm; r3 gps; r5 laser+camera), every robot needs f1. r3 by gps (1+2);
// r5 watches r1 (ps5 1 + camera 2), computes f2 about r1 (ps3 1) and sends it (0.5+0.5);
// r5's own f1 through r3 (cs_own 0.5+0.5, ps5 about r3 1, ps4 1 = 3) beats laser (4.5):
// 3 + 3 + 2 + 3 = 11, the conformance case valid_optimum.json.
TEST(BruteForce, SpecTeamOptimumIs11) {
  const Problem p = conformance("team.yaml");
  const auto r = bruteForceOptimum(p, true);
  expectSound(p, r);
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 11.0, 1e-9) << dump(p, *r.best);
  // The optimum is unique up to node order: it has the hand solution's probability.
  EXPECT_NEAR(r.figures.successProbability, 0.80771304521, 1e-9);
  EXPECT_EQ(r.best->nodes.size(), 9u);

  // A complete solution exists, so the unrestricted optimum is the same.
  const auto partial = bruteForceOptimum(p, false);
  expectSound(p, partial);
  EXPECT_EQ(compareSolutions(partial.figures, r.figures), 0);
}

// team4 adds r2 (comm only) to the spec team. r1 and r2 can only receive f1 by cs_other
// from a robot that makes f2 about them, which needs f3 about them: a camera, i.e. r5.
// So r5 pays camera 2 once and ps5 + ps3 + cs_other (send 0.5, receive 0.5) = 3 for each
// of r1 and r2; r3 takes gps (3); r5's own position costs 3 via r3 (cs_own both ends 1,
// ps5 about r3 1, ps4 1; camera paid) rather than 4.5 by laser. MSS: goal:r1 draws on r1,
// r5, r3 = 3; MTH: r5 links to 2 robots. Total 3 + 2 + 3 + 3 + 3 = 14.
TEST(BruteForce, Team4OptimumIs14) {
  const Problem p = conformance("team4.yaml");
  const auto r = bruteForceOptimum(p, true);
  expectSound(p, r);
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 14.0, 1e-9) << dump(p, *r.best);
  // ps1_gps 0.99, six communication ends 0.98, ps5 x3 0.95, ps4 0.99, ps3 x2 0.99.
  EXPECT_NEAR(r.figures.successProbability, std::pow(0.99, 4) * std::pow(0.98, 6) * std::pow(0.95, 3), 1e-9);
}

// team4_tight: max_subteam 2, max_help 1. r1 (and likewise r2) gets f1 only from r5
// (as above), and then goal:r1 draws on r1, r5 and whoever r5's own f1 comes from: with
// MSS 2 that must be r5 alone, i.e. laser. MTH 1 lets r5 link to only one of r1, r2, and
// nobody else can serve them: no complete solution. The best partial one serves three:
// r3 by gps (3), r5 by laser (1.5 + 3), and one of r1/r2 through r5 (camera 2 + ps5 1 +
// ps3 1 + cs_other 1) = 3 + 4.5 + 5 = 12.5. (r5 via r3 would cost 3 instead of 4.5 but
// then no comm-only robot can be served within MSS 2: two robots only.)
TEST(BruteForce, Team4TightHasNoCompleteSolution) {
  const Problem p = conformance("team4_tight.yaml");
  const auto complete = bruteForceOptimum(p, true);
  EXPECT_TRUE(complete.exhausted);
  EXPECT_EQ(complete.rejected, 0u);
  EXPECT_FALSE(complete.best.has_value()) << dump(p, *complete.best);

  const auto r = bruteForceOptimum(p, false);
  expectSound(p, r);
  EXPECT_FALSE(r.figures.complete);
  ASSERT_EQ(r.figures.assigned.size(), 3u);
  EXPECT_NEAR(r.figures.cost, 12.5, 1e-9) << dump(p, *r.best);
  const auto who = names(p, r.figures.assigned);
  EXPECT_TRUE(who == (std::vector<std::string>{"r1", "r3", "r5"}) ||
              who == (std::vector<std::string>{"r2", "r3", "r5"}));
  // laser 0.97, gps 0.99, ps5 0.95, ps3 0.99, two communication ends 0.98.
  EXPECT_NEAR(r.figures.successProbability, 0.97 * 0.99 * 0.95 * 0.99 * 0.98 * 0.98, 1e-9);
}

// examples/dissertation/README.md argues 17 by hand: r3, r4 by gps (3 + 3), camera on r5
// (2), r1 and r2 served by r5 (3 + 3), r5's own f1 via r3 or r4 (3).
TEST(BruteForce, DissertationOptimumIs17) {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  const Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  const auto r = bruteForceOptimum(p, true);
  expectSound(p, r);
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9) << dump(p, *r.best);
  // 0.99^2 (ps1_gps) 0.98^6 (communication) 0.95^3 (ps5) 0.99 (ps4) 0.99^2 (ps3).
  EXPECT_NEAR(r.figures.successProbability, std::pow(0.99, 5) * std::pow(0.98, 6) * std::pow(0.95, 3), 1e-9);
}

// Random tiny problems: the reference is valid and no random valid solution beats it.
TEST(BruteForce, NoRandomValidSolutionBeatsIt) {
  test::RandomProblemOptions options;
  options.minRobots = 3;
  options.maxRobots = 4;
  constexpr int kSeeds = 40;
  constexpr std::uint64_t kBudget = 300'000;
  int exhausted = 0, withComplete = 0, randomComplete = 0, servedSome = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(static_cast<std::uint64_t>(seed) * 7919 + 1);
    const Problem p = test::randomProblem(rng, options);
    const auto best = bruteForceOptimum(p, false, kBudget);
    const auto complete = bruteForceOptimum(p, true, kBudget);
    if (!best.exhausted || !complete.exhausted) continue;
    ++exhausted;
    expectSound(p, best);
    EXPECT_EQ(complete.rejected, 0u);
    if (!best.figures.assigned.empty()) ++servedSome;
    if (complete.best) {
      ++withComplete;
      expectSound(p, complete);
      EXPECT_TRUE(complete.figures.complete);
      EXPECT_EQ(compareSolutions(best.figures, complete.figures), 0) << "a complete optimum is the optimum";
    } else {
      EXPECT_FALSE(best.figures.complete);
    }
    for (int k = 0; k < 20; ++k) {
      const TeamSolution s = test::randomValidSolution(p, rng);
      const ValidationReport rep = validate(p, s);
      ASSERT_TRUE(rep.valid()) << rep.violations[0].message;
      EXPECT_GE(compareSolutions(rep.figures, best.figures), 0)
          << "random solution (" << rep.figures.assigned.size() << " robots, cost " << rep.figures.cost
          << ") beats the brute force (" << best.figures.assigned.size() << ", " << best.figures.cost << ")\n"
          << dump(p, s);
      if (rep.figures.complete) {
        ++randomComplete;
        ASSERT_TRUE(complete.best.has_value()) << "a complete solution exists\n" << dump(p, s);
        EXPECT_LE(complete.figures.cost, rep.figures.cost + 1e-9);
      }
    }
  }
  std::printf(
      "brute force: %d/%d seeds exhausted, %d with a complete optimum, %d serving someone, "
      "%d complete random solutions\n",
      exhausted, kSeeds, withComplete, servedSome, randomComplete);
  EXPECT_GE(exhausted, kSeeds * 3 / 4);
  EXPECT_GT(withComplete, 0);  // the property is not vacuous
  EXPECT_GT(randomComplete, 0);
}

// The budget stops the search and says so.
TEST(BruteForce, BudgetIsReported) {
  const Problem p = conformance("team4.yaml");
  const auto r = bruteForceOptimum(p, true, 10);
  EXPECT_FALSE(r.exhausted);
  EXPECT_LE(r.explored, 11u);
  const auto full = bruteForceOptimum(p, true);
  EXPECT_TRUE(full.exhausted);
  EXPECT_GT(full.explored, 10u);
}

}  // namespace
}  // namespace sbcorla
