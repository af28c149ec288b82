// ECA and ERA (Algorithm 5): second-level chunks, robot-type orderings, binding helpers;
// learned chunks reused on other teams; changed definitions refused; every answer valid.

#include <gtest/gtest.h>

#include <future>
#include <set>

#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using test::dump;

/// EL (small population) then harvest: the chunks `sbcorla learn` would store.
std::vector<FirstLevelChunk> learn(const Problem& p, std::uint64_t seed) {
  ElParams params;
  params.population = 100;
  params.seed = seed;
  ElSolver el(params);
  const SolveResult r = el.solve(p, Termination{});
  return harvestChunks(p, r.solution);
}

SolveResult eca(const Problem& p, std::vector<FirstLevelChunk> chunks, bool randomised = false,
                std::uint64_t trials = 0, std::uint64_t seed = 1) {
  EcaParams params;
  params.trials = trials;
  params.seed = seed;
  ChunkSearchSolver solver(params, randomised, std::move(chunks));
  Termination t;
  t.timeLimit(20);
  return solver.solve(p, t);
}

TEST(Eca, BadParametersAreRejected) {
  EXPECT_THROW(makeSolver("eca", {{"seed", 3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("era", {{"trails", 3}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("eca", {{"repo", "scs.db"}}), std::invalid_argument);  // a store is given, never named
  EXPECT_THROW(makeSolver("eca", {{"max_bindings", 0}}), std::invalid_argument);
  EcaParams p;
  p.limits.perRobotType = 0;
  EXPECT_THROW((ChunkSearchSolver{p, false}), std::invalid_argument);
}

TEST(Eca, RebuildsTheDissertationOptimumFromItsOwnChunks) {
  const Problem p = dissertation();
  const auto chunks = harvestChunks(p, test::dissertationSolution(p));  // three chunks (test_chunks)
  const ChunkLibrary library(p, chunks);
  EXPECT_EQ(library.relevant().size(), 3u);
  // By capability (capability.hpp): type 5 plays the GPS chunk's receiver and the relay
  // chunk's (it needs only comm), type 4 its own chunk and the relay's, type 6 the relay's.
  EXPECT_EQ(library.forType("5").size(), 2u);
  EXPECT_EQ(library.forType("4").size(), 2u);
  EXPECT_EQ(library.forType("6").size(), 1u);
  EXPECT_EQ(library.secondLevelCount(), 5u);
  EXPECT_TRUE(library.gaps().empty());
  const SolveResult r = eca(p, chunks);
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_TRUE(r.figures.complete);
  // The chunks share what the hand-built solution shares (r3's GPS position feeds both
  // r3's goal and r5's derivation), so the first ordering already rebuilds cost 17.
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  // Robot types 6, 6, 5, 5, 4: 5!/(2! 2! 1!) = 30 distinct orderings, each visited once.
  EXPECT_EQ(r.stats.iterations, 30u);
  EXPECT_TRUE(r.stats.extra["orderings_exhausted"].get<bool>());
}

TEST(Eca, UnderMinSuccessAChunkThatWouldServeTooRarelyIsNotPlaced) {
  Problem p = dissertation();
  const auto chunks = harvestChunks(p, test::dissertationSolution(p));
  // Closures in the optimum: r3, r4 0.99 (their GPS); r5 0.99 * 0.98 * 0.98 * 0.95 * 0.99 =
  // 0.894224 (r3's position relayed, its camera on r3, ps4); r1, r2 that times their own
  // camera view, ps3 and the link, 0.95 * 0.99 * 0.98 * 0.98: 0.807713.
  p.task.minSuccess = 0.8;
  {
    const SolveResult r = eca(p, chunks);
    ASSERT_TRUE(validate(p, r.solution).valid());
    EXPECT_EQ(r.figures.assigned.size(), 5u);
  }
  // r5's camera turns out to work half of the time: the flows of r1, r2 (r5 sees them) and r5
  // (it sees r3) all use it and fall under the floor; r3's and r4's do not use the camera.
  p.estimates.set(*p.team.findRobot("r5"), *p.team.findSchema("ps5"), 0.5);
  const SolveResult r = eca(p, chunks);
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  std::vector<std::string> assigned;
  for (RobotId robot : r.figures.assigned) assigned.push_back(p.team.robot(robot).id);
  EXPECT_EQ(assigned, (std::vector<std::string>{"r3", "r4"}));
  // No goal is fed by a flow under the floor: the chunks were refused, not placed and discounted.
  for (const SolutionEdge& e : r.solution.edges) {
    if (!e.to.isGoal()) continue;
    EXPECT_GE(closureSuccess(p, r.solution, e.to.index), 0.8) << p.team.robot(e.to.index).id;
  }
}

TEST(Eca, SkipsWithAWarningTheChunksHarvestingCouldNotHaveMade) {
  // A cyclic chunk stored by an earlier sbcorla's import (or another program) made ECA, the
  // portfolio and online sessions die with SIGSEGV.
  const Problem p = dissertation();
  std::vector<FirstLevelChunk> chunks = harvestChunks(p, test::dissertationSolution(p));
  FirstLevelChunk cyclic;
  for (const FirstLevelChunk& c : chunks)
    if (c.nodes.size() >= 2) cyclic = c;
  ASSERT_GE(cyclic.nodes.size(), 2u);
  const ChunkEdge first = cyclic.edges.front();
  ASSERT_NE(first.to, kChunkOutput);
  cyclic.edges.push_back({first.to, first.from, first.info});
  cyclic.cost += 1;  // another key: stored beside the good chunk
  ASSERT_TRUE(chunkDefect(cyclic).has_value());
  test::TempDir dir;
  const auto repoFile = (dir.path() / "scs.db").string();
  {
    auto store = openStore(repoFile);
    store->storeChunks(chunks);
    store->storeChunks({cyclic});  // the store keeps what it is given: the readers check
  }
  ChunkSearchSolver solver(EcaParams{}, false, openStore(repoFile, StoreAccess::ReadOnly));
  std::vector<std::string> warnings;
  SearchHooks hooks;
  hooks.warning = [&](const std::string& m) { warnings.push_back(m); };
  solver.setHooks(hooks);
  const SolveResult r = solver.solve(p, Termination{});
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);  // the good chunks still rebuild the optimum
  EXPECT_EQ(r.stats.extra.value("chunks_rejected_malformed", 0), 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 of the"), std::string::npos) << warnings[0];
}

TEST(Eca, SkipsAChunkWhoseEdgesTheTeamsSchemasCannotCarry) {
  // Found by fuzz_chunk_import: an edge retyped to another declared type (ps5 gives f3, the
  // chunk said f4) kept the chunk's shape and fingerprint, and ECA built an invalid solution.
  const Problem p = dissertation();
  const std::vector<FirstLevelChunk> good = harvestChunks(p, test::dissertationSolution(p));
  std::vector<FirstLevelChunk> chunks = good;
  std::size_t mutated = 0;
  for (const FirstLevelChunk& c : good)
    for (std::size_t e = 0; e < c.edges.size(); ++e) {
      if (c.edges[e].to == kChunkOutput) continue;
      for (const InfoType& other : p.team.infoTypes()) {
        if (other.name == c.edges[e].info) continue;
        FirstLevelChunk bad = c;
        bad.edges[e].info = other.name;
        bad.cost = 0.001 * static_cast<double>(chunks.size());  // another key, ranked before the good ones
        ASSERT_FALSE(chunkDefect(bad).has_value());             // nothing in the chunk alone tells
        chunks.push_back(bad);
        ++mutated;
      }
    }
  ASSERT_GT(mutated, 0u);
  ChunkSearchSolver solver(EcaParams{}, false, chunks);
  const SolveResult r = solver.solve(p, Termination{});
  const ValidationReport report = validate(p, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);
  EXPECT_EQ(r.stats.extra.value("chunks_rejected_malformed", 0u), mutated);
  EXPECT_EQ(r.stats.extra.value("chunks_relevant", 0u), good.size());
}

TEST(Eca, LearnedOnOneTeamSolvesAnotherTeamOfTheApplication) {
  test::TempDir dir;
  const auto repoFile = (dir.path() / "scs.db").string();
  const Problem learnedOn = generateApplication(Application::A, 25, 1);
  { openStore(repoFile)->storeChunks(learn(learnedOn, 1)); }
  // Another seed and another size: none of these robots was seen while learning, but
  // their robot types were (ECA needs that: the dissertation's section 4.3).
  const Problem target = generateApplication(Application::A, 12, 7);
  std::set<std::string> known;
  for (const Robot& r : learnedOn.team.robots()) known.insert(r.type);
  for (const Robot& r : target.team.robots()) ASSERT_TRUE(known.count(r.type)) << r.type;
  EcaParams params;
  params.trials = 200;
  ChunkSearchSolver solver(params, false, openStore(repoFile, StoreAccess::ReadOnly));
  const SolveResult r = solver.solve(target, Termination{});
  const ValidationReport report = validate(target, r.solution);
  ASSERT_TRUE(report.valid()) << dump(report);
  EXPECT_TRUE(r.figures.complete);
  EXPECT_GE(r.stats.firstSolutionSeconds, 0.0);
  EXPECT_GT(r.stats.extra["second_level_chunks"].get<int>(), 0);
  EXPECT_TRUE(r.stats.extra["uncovered"].empty());
  // A team with a robot type the learned team lacks (A, 12 robots, seed 5 has two
  // comm-only robots): a learned role that only receives over comm is theirs to play, so
  // they are served although no chunk was harvested for their type's name.
  const Problem unseen = generateApplication(Application::A, 12, 5);
  std::vector<RobotId> commOnly;
  for (RobotId id = 0; id < unseen.team.robotCount(); ++id)
    if (unseen.team.robot(id).type == "comm") commOnly.push_back(id);
  ASSERT_EQ(commOnly.size(), 2u);
  ASSERT_FALSE(known.count("comm"));
  const SolveResult partial = solver.solve(unseen, Termination{});
  ASSERT_TRUE(validate(unseen, partial.solution).valid());
  EXPECT_TRUE(partial.stats.extra["uncovered"].empty()) << partial.stats.extra.dump();
  for (RobotId id : commOnly)
    EXPECT_TRUE(std::find(partial.figures.assigned.begin(), partial.figures.assigned.end(), id) !=
                partial.figures.assigned.end())
        << unseen.team.robot(id).id;
}

TEST(Eca, ChunksWithChangedDefinitionsAreNotReused) {
  const Problem p = dissertation();
  const auto chunks = harvestChunks(p, test::dissertationSolution(p));
  // The same team with ps1_gps dearer: every chunk using it (all three: type 5 localises by
  // GPS, and types 4 and 6 through a type-5 robot) has another fingerprint now.
  std::string team = teamToYaml(p.team);
  const auto at = team.find("name: ps1_gps");
  ASSERT_NE(at, std::string::npos);
  const auto costAt = team.find("cost: 1", at);
  ASSERT_NE(costAt, std::string::npos);
  team.replace(costAt, 7, "cost: 1.25");
  auto parsed = parseTeamText(team, "changed.yaml");
  Problem changed{std::move(parsed.team), {}};
  changed.task = parseTaskText(taskToYaml(p.team, p.task), "task.yaml", changed.team);
  const ChunkLibrary library(changed, chunks);
  EXPECT_EQ(library.rejectedDefinitions(), 3u);
  EXPECT_TRUE(library.relevant().empty());
  EXPECT_EQ(library.gaps().size(), 3u);
  const SolveResult r = eca(changed, chunks);
  EXPECT_TRUE(r.solution.empty());
  EXPECT_EQ(r.stats.extra["uncovered"].size(), 3u);
  // A change elsewhere (a schema no chunk uses) keeps them all.
  std::string other = teamToYaml(p.team);
  const auto ms = other.find("name: ms");
  other.replace(other.find("cost: 0.5", ms), 9, "cost: 0.75");
  auto parsedOther = parseTeamText(other, "other.yaml");
  Problem unrelated{std::move(parsedOther.team), {}};
  unrelated.task = parseTaskText(taskToYaml(p.team, p.task), "task.yaml", unrelated.team);
  EXPECT_EQ(ChunkLibrary(unrelated, chunks).relevant().size(), 3u);
}

TEST(Eca, ReportsRobotTypesNoChunkCovers) {
  const Problem p = dissertation();
  auto chunks = harvestChunks(p, test::dissertationSolution(p));
  // Keep only the chunk for type 5 (GPS): types 6 and 4 are uncovered.
  std::erase_if(chunks, [](const FirstLevelChunk& c) { return c.receiverType() != "5"; });
  ASSERT_EQ(chunks.size(), 1u);
  const SolveResult r = eca(p, chunks);
  EXPECT_TRUE(validate(p, r.solution).valid());
  EXPECT_EQ(r.figures.assigned.size(), 2u);  // r3 and r4
  const auto& gaps = r.stats.extra["uncovered"];
  ASSERT_EQ(gaps.size(), 2u);
  std::set<std::string> types;
  for (const auto& g : gaps) {
    types.insert(g["robot_type"].get<std::string>());
    EXPECT_EQ(g["missing_types"], nlohmann::json::array({"f1"}));
  }
  EXPECT_EQ(types, (std::set<std::string>{"4", "6"}));
}

TEST(Eca, EveryApplicationEverySolutionValid) {
  for (Application app : {Application::A, Application::B, Application::C, Application::D}) {
    const Problem learnedOn = generateApplication(app, 10, 1);
    const auto chunks = learn(learnedOn, 1);
    ASSERT_FALSE(chunks.empty()) << applicationInfo(app).letter;
    for (std::uint64_t seed : {2, 3}) {
      const Problem target = generateApplication(app, 8, seed);
      for (bool randomised : {false, true}) {
        const SolveResult r = eca(target, chunks, randomised, 300, seed);
        const ValidationReport report = validate(target, r.solution);
        ASSERT_TRUE(report.valid()) << applicationInfo(app).letter << " seed " << seed << (randomised ? " era" : " eca")
                                    << "\n"
                                    << dump(report);
        EXPECT_EQ(r.figures.assigned, report.figures.assigned);
      }
    }
  }
}

TEST(Era, SameSeedSameAnswerAndTrialsBound) {
  const Problem p = generateApplication(Application::D, 10, 2);
  const auto chunks = learn(p, 2);
  const SolveResult a = eca(p, chunks, true, 50, 9), b = eca(p, chunks, true, 50, 9);
  EXPECT_EQ(a.solution.nodes, b.solution.nodes);
  EXPECT_EQ(a.solution.edges, b.solution.edges);
  EXPECT_EQ(a.stats.iterations, 50u);
  EXPECT_TRUE(validate(p, a.solution).valid());
}

TEST(LearnCli, TwoLearnersIntoOneRepositoryAtOnceLoseNothing) {
  test::TempDir dir;
  std::vector<std::vector<std::string>> problems;
  for (std::uint64_t seed : {1, 2}) {
    const auto sub = dir.path() / ("B" + std::to_string(seed));
    std::filesystem::create_directories(sub);
    ASSERT_EQ(test::runCli(
                  {"generate", "--app", "B", "--robots", "12", "--seed", std::to_string(seed), "--out", sub.string()})
                  .exitCode,
              0);
    problems.push_back({"--team", (sub / "team.yaml").string(), "--task", (sub / "task.yaml").string()});
  }
  const auto learn = [&](std::size_t k, const std::string& repo) {
    std::vector<std::string> args{"learn", "--repo", repo, "-p", "120", "-g", "15", "--seed", "5"};
    args.insert(args.end(), problems[k].begin(), problems[k].end());
    return test::runCli(args);
  };
  const auto shared = (dir.path() / "shared.db").string();
  auto a = std::async(std::launch::async, [&] { return learn(0, shared); });
  auto b = std::async(std::launch::async, [&] { return learn(1, shared); });
  ASSERT_EQ(a.get().exitCode, 0);
  ASSERT_EQ(b.get().exitCode, 0);
  // Each learner alone (same seed: the same chunks) into its own file.
  ASSERT_EQ(learn(0, (dir.path() / "one.db").string()).exitCode, 0);
  ASSERT_EQ(learn(1, (dir.path() / "two.db").string()).exitCode, 0);
  std::set<std::string> expected, got;
  for (const char* f : {"one.db", "two.db"})
    for (const auto& c : openStore(dir.path() / f)->query()) expected.insert(c.key());
  const auto both = openStore(shared);
  for (const auto& c : both->query()) got.insert(c.key());
  EXPECT_EQ(got, expected);
  EXPECT_GT(expected.size(), 5u);
  EXPECT_TRUE(both->integrityOk());
}

TEST(EcaCli, SolveReadsTheRepository) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto repo = (dir.path() / "scs.db").string(), out = (dir.path() / "eca.json").string();
  auto r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "eca", "--repo", repo, "--out", out});
  EXPECT_EQ(r.exitCode, 2);  // no repository yet
  EXPECT_NE(r.err.find("no such repository"), std::string::npos) << r.err;
  r = test::runCli({"chunks", "harvest", "--repo", repo, "--team", team, "--task", task, "--solution",
                    (ex / "solution.json").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "eca", "--repo", repo, "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("5 of 5 robots assigned, cost 17"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("5 second-level chunks"), std::string::npos) << r.out;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
  r = test::runCli({"solve", "--team", team, "--task", task, "--algo", "era", "--repo", repo, "--seed", "4", "--trials",
                    "20", "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(test::runCli({"check", "--team", team, "--task", task, "--solution", out}).exitCode, 0);
}

}  // namespace
}  // namespace sbcorla
