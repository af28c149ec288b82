// The team assembler keeps what it learns of helpers across states (what each can send, whom
// that draws on, what a robot brings to a role) and drops it where it no longer holds. An
// assembler that has tried and undone many assignments must build exactly what a fresh one
// builds from the assignments it kept.

#include <gtest/gtest.h>

#include <numeric>
#include <utility>
#include <vector>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/potential_solution.hpp"
#include "sbcorla/search/team_assembler.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {
namespace {

struct Kept {
  RobotId robot;
  std::uint32_t potential;
  TeamAssembler::Mark before;
};

// Replays `kept` on a fresh assembler and compares the graphs.
void expectFreshAgrees(const Problem& p, const std::vector<PotentialSolution>& all, const std::vector<RobotId>& helpers,
                       const std::vector<Kept>& kept, const TeamAssembler& worn) {
  TeamAssembler fresh(p);
  for (const Kept& k : kept) ASSERT_TRUE(fresh.assign(k.robot, all[k.potential], helpers)) << "robot " << k.robot;
  ASSERT_EQ(fresh.solution().nodes.size(), worn.solution().nodes.size());
  ASSERT_EQ(fresh.solution().edges.size(), worn.solution().edges.size());
  for (std::size_t i = 0; i < worn.solution().nodes.size(); ++i)
    ASSERT_TRUE(fresh.solution().nodes[i] == worn.solution().nodes[i]) << "node " << i;
  for (std::size_t i = 0; i < worn.solution().edges.size(); ++i)
    ASSERT_TRUE(fresh.solution().edges[i] == worn.solution().edges[i]) << "edge " << i;
  EXPECT_NEAR(fresh.cost(), worn.cost(), 1e-9);
}

TEST(TeamAssembler, WhatItKeepsOfHelpersNeverChangesAnAssignment) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    for (const auto& [robotCount, seed] : {std::pair{20, 1}, {20, 2}, {20, 3}, {60, 1}, {200, 1}}) {
      SCOPED_TRACE(::testing::Message() << "application " << static_cast<int>(app) << ", " << robotCount
                                        << " robots, seed " << seed);
      const Problem p = generateApplication(app, robotCount, static_cast<std::uint64_t>(seed));
      const auto all = enumeratePotentialSolutions(p);
      std::vector<RobotId> helpers(p.team.robotCount());
      std::iota(helpers.begin(), helpers.end(), 0);
      Rng rng(static_cast<std::uint64_t>(seed));
      rng.shuffle(helpers);
      std::vector<RobotId> robots = helpers;
      rng.shuffle(robots);

      TeamAssembler worn(p);
      std::vector<Kept> kept;
      std::size_t undone = 0, step = 0;
      for (RobotId r : robots) {
        auto mine = potentialSolutionsFor(p.team, r, all);
        rng.shuffle(mine);
        // Attempts that are undone: they fill the memos in states that do not last.
        for (std::size_t i = 0; i < mine.size() && i < 8; ++i) {
          const auto m = worn.mark();
          if (worn.assign(r, all[mine[i]], helpers)) worn.rollback(m);
        }
        // Every third robot, the last kept assignment is undone too (its robots' stamps come back).
        if (!kept.empty() && ++step % 3 == 0) {
          worn.rollback(kept.back().before);
          kept.pop_back();
          ++undone;
        }
        for (auto idx : mine) {
          const auto m = worn.mark();
          if (worn.assign(r, all[idx], helpers)) {
            kept.push_back({r, idx, m});
            break;
          }
        }
        expectFreshAgrees(p, all, helpers, kept, worn);
        if (::testing::Test::HasFatalFailure()) return;
      }
      EXPECT_GE(kept.size(), p.team.robotCount() / 3);  // the comparison covered real plans
      EXPECT_GT(undone, 0U);
      const auto report = validate(p, worn.solution());
      EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations.front().message);
    }
  }
}

}  // namespace
}  // namespace sbcorla
