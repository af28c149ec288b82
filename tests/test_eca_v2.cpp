// ECA v.2 (chunks/eca_v2.hpp): chunks serve whom they can, CA's schemas the rest, so teams
// with robot types no chunk covers are still solved; always valid, never worse than ECA.

#include <gtest/gtest.h>

#include "sbcorla/chunks/eca_v2.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "support/fixtures.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using test::dump;

SolveResult ecaV2(const Problem& p, std::vector<FirstLevelChunk> chunks) {
  EcaV2Params params;
  params.ca.trials = 500;
  return EcaV2Solver(params, std::move(chunks)).solve(p, Termination{}.timeLimit(30));
}

SolveResult ecaOnly(const Problem& p, std::vector<FirstLevelChunk> chunks) {
  return ChunkSearchSolver(EcaParams{}, false, std::move(chunks)).solve(p, Termination{}.timeLimit(30));
}

void expectValid(const Problem& p, const SolveResult& r) {
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_EQ(report.figures.assigned, r.figures.assigned);
}

TEST(EcaV2, BadParametersAreRejected) {
  EcaV2Params p;
  p.chunkShare = 0;
  EXPECT_THROW(EcaV2Solver{p}, std::invalid_argument);
  p.chunkShare = 1.5;
  EXPECT_THROW(EcaV2Solver{p}, std::invalid_argument);
  p = {};
  p.ca.base = TeamSolution{};
  EXPECT_THROW(EcaV2Solver{p}, std::invalid_argument);
  EXPECT_THROW(makeSolver("eca2", {{"seed", 1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("eca2", {{"ca_trials", -1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("eca2", {{"max_bindings", 0}}), std::invalid_argument);
}

TEST(EcaV2, SolvesRobotTypesNoChunkCovers) {
  const Problem p = dissertation();
  auto chunks = harvestChunks(p, test::dissertationSolution(p));
  // Only the chunk for robot type 5 (GPS): ECA serves r3 and r4 and nobody else.
  std::erase_if(chunks, [](const FirstLevelChunk& c) { return c.receiverType() != "5"; });
  const SolveResult eca = ecaOnly(p, chunks);
  ASSERT_EQ(eca.figures.assigned.size(), 2u);
  const SolveResult r = ecaV2(p, chunks);
  expectValid(p, r);
  EXPECT_TRUE(r.figures.complete);
  EXPECT_EQ(r.stats.extra["best_from"], "chunks+schemas");
  EXPECT_EQ(r.stats.extra["chunk_assigned"].get<int>(), 2);
  EXPECT_EQ(r.stats.extra["schema_assigned"].get<int>(), 3);
  EXPECT_EQ(r.stats.extra["uncovered_by_chunks"].size(), 2u);
  // Never better than the proven optimum (17), never worse than ECA alone.
  EXPECT_GE(r.figures.cost, 17.0 - 1e-9);
  EXPECT_LE(compareSolutions(r.figures, eca.figures), 0);
}

TEST(EcaV2, WithoutChunksItIsCa) {
  const Problem p = generateApplication(Application::D, 6, 4);
  EcaV2Params params;
  params.ca.trials = 300;
  const SolveResult r = EcaV2Solver(params).solve(p, Termination{}.timeLimit(30));  // no store
  expectValid(p, r);
  EXPECT_FALSE(r.stats.extra["repository_found"].get<bool>());
  CaParams ca;
  ca.trials = 300;
  const SolveResult plain = CaSolver(ca).solve(p, Termination{}.timeLimit(30));
  EXPECT_EQ(compareSolutions(r.figures, plain.figures), 0);
  if (!r.figures.assigned.empty()) {
    EXPECT_EQ(r.stats.extra["best_from"], "schemas");
  }
}

TEST(EcaV2, CompletesTeamsWhoseTypesChunksDoNotTransfer) {
  // Application C: every robot's type is its formation position, so chunks learned on one
  // team rarely fit another (ECA's limitation, section 4.3); v.2 still serves everyone.
  const Problem learnedOn = generateApplication(Application::C, 8, 1);
  ElParams params;
  params.population = 100;
  params.seed = 1;
  const SolveResult learned = ElSolver(params).solve(learnedOn, Termination{});
  const auto chunks = harvestChunks(learnedOn, learned.solution);
  for (std::uint64_t seed : {2, 3}) {
    const Problem target = generateApplication(Application::C, 10, seed);
    const SolveResult eca = ecaOnly(target, chunks);
    const SolveResult r = ecaV2(target, chunks);
    expectValid(target, r);
    EXPECT_LE(compareSolutions(r.figures, eca.figures), 0) << "seed " << seed;
    const SolveResult exact = WarmStartedExactSolver().solve(target, Termination{}.timeLimit(30));
    ASSERT_EQ(exact.status, SolveStatus::Optimal) << "seed " << seed;
    EXPECT_EQ(r.figures.assigned.size(), exact.figures.assigned.size()) << "seed " << seed;
    EXPECT_GE(compareSolutions(r.figures, exact.figures), 0) << "seed " << seed;
  }
}

TEST(EcaV2, SameAnswerTwice) {
  const Problem p = dissertation();
  auto chunks = harvestChunks(p, test::dissertationSolution(p));
  std::erase_if(chunks, [](const FirstLevelChunk& c) { return c.receiverType() == "6"; });
  const SolveResult a = ecaV2(p, chunks), b = ecaV2(p, chunks);
  EXPECT_EQ(compareSolutions(a.figures, b.figures), 0);
  EXPECT_EQ(a.stats.extra["best_from"], b.stats.extra["best_from"]);
}

}  // namespace
}  // namespace sbcorla
