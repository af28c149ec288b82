// Evidence per chunk (issue 19): outcomes on a plan count trials of the chunks of the flows
// they cover, the repository keeps them (across opens, upgraded from version 3), the chunk
// searches rank by the posterior and do not place a chunk under min_success; forgetting
// brings a distrusted robot back after the number of events its formula gives.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/online/evidence_store.hpp"
#include "sbcorla/online/online_session.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

/// Two robots of one type, each able to get f1 from its GPS or its laser: two chunks of equal
/// cost (schema 1 + sensor 1), one node, one robot; declared success 0.95 each.
Problem twoWays(std::optional<double> minSuccess = std::nullopt) {
  auto parsed = parseTeamText(R"(team:
  sensors: {gps: {cost: 1}, laser: {cost: 1}}
  info_types:
    f1: {about: self}
  schemas:
    - {name: ps_gps, kind: perceptual, sensors: [gps], inputs: [], output: f1, cost: 1, success: 0.95}
    - {name: ps_laser, kind: perceptual, sensors: [laser], inputs: [], output: f1, cost: 1, success: 0.95}
  robots:
    - {id: r1, sensors: [gps, laser]}
    - {id: r2, sensors: [gps, laser]}
task: {requires: [f1]}
)",
                              "two_ways.yaml");
  Problem p{std::move(parsed.team), *parsed.task};
  p.task.minSuccess = minSuccess;
  return p;
}

/// The one-node chunk giving a robot of `problem` f1 through `schema`, as harvesting keys it.
FirstLevelChunk chunkOf(const Problem& problem, const std::string& schema) {
  TeamSolution s;
  const auto n = s.add({0, *problem.team.findSchema(schema), Role::None, kNoId});
  s.connect(NodeRef::instance(n), NodeRef::goal(0), *problem.team.findInfoType("f1"));
  return harvestChunks(problem, s).at(0);
}

OnlineParams quiet() {
  OnlineParams p;
  p.improveAlgo = "ca";
  p.improveParams = {{"trials", 10}};
  return p;
}

OnlineEvent outcomes(std::vector<ExecutionOutcome> list) {
  OnlineEvent e;
  e.kind = OnlineEvent::Kind::Outcomes;
  e.outcomes = std::move(list);
  return e;
}

/// The schema of the one node serving `robot` in the session's plan.
std::string schemaServing(const OnlineSession& s, const std::string& robot) {
  const Problem& p = s.problem();
  for (const auto& n : s.plan().solution.nodes)
    if (p.team.robot(n.robot).id == robot) return p.team.schema(n.schema).name;
  return "";
}

TEST(ChunkEvidence, OutcomesCountOneTrialPerFullyReportedFlowByChunkKey) {
  OnlineSession s(twoWays(), quiet());
  ASSERT_EQ(s.plan().flows.size(), 2u);  // one goal edge per robot
  const std::string used = schemaServing(s, "r1");
  ASSERT_EQ(schemaServing(s, "r2"), used);  // CA gives both the same (cheapest, first) way
  const std::string key = chunkOf(s.problem(), used).key();
  EXPECT_EQ(s.plan().flows[0].chunk.key(), key);
  // r1's node succeeds, r2's fails: two trials of the one chunk, one success.
  s.apply(outcomes({{0, "", "", true}, {1, "", "", false}}));
  ASSERT_EQ(s.accommodation().chunkEvidence().size(), 1u);
  EXPECT_EQ(s.accommodation().chunkEvidence().at(key).trials, 2u);
  EXPECT_EQ(s.accommodation().chunkEvidence().at(key).successes, 1u);
  // Only r1's node reported (by robot and schema): r2's flow is not a trial.
  s.apply(outcomes({{std::nullopt, "r1", used, false}}));
  EXPECT_EQ(s.accommodation().chunkEvidence().at(key).trials, 3u);
  EXPECT_EQ(s.accommodation().chunkEvidence().at(key).successes, 1u);
  const auto fresh = s.accommodation().takeNewChunks();
  ASSERT_EQ(fresh.size(), 1u);
  EXPECT_EQ(fresh[0].chunk.key(), key);
  EXPECT_EQ(fresh[0].trials, 3);
  EXPECT_EQ(fresh[0].successes, 1);
  EXPECT_TRUE(s.accommodation().takeNewChunks().empty());
  // The posterior, k = 10, declared 0.95: (10 * 0.95 + 1) / (10 + 3) = 10.5 / 13.
  EXPECT_NEAR(chunkPosterior(0.95, {3, 1}, 10), 10.5 / 13, 1e-15);
}

TEST(ChunkEvidence, AFlowIsATrialOnlyWhenEveryNodeIsReported) {
  // The dissertation's team: r1's flow is 5 nodes, its position received from r5 (r1's
  // receive; on r5: the send, ps3 and ps5 about r1, and r5's laser), r5's own flow is its
  // laser alone, r3's and r4's their GPS. r1 and r2 share one chunk, r3 and r4 another.
  OnlineSession s(test::dissertation(), quiet());
  const PlanVersion v = s.plan();
  std::vector<RobotId> owners;
  for (const SolutionEdge& e : v.solution.edges)
    if (e.to.isGoal()) owners.push_back(e.to.index);
  ASSERT_EQ(v.flows.size(), 5u);
  ASSERT_EQ(owners.size(), 5u);
  // Each flow's nodes are its robot's goal closure (solution_figures.hpp computes it apart).
  for (std::size_t i = 0; i < v.flows.size(); ++i) {
    std::vector<std::uint32_t> nodes;
    for (const auto& n : v.flows[i].nodes) nodes.push_back(n.index);
    EXPECT_EQ(nodes, goalClosure(v.solution, owners[i])) << "flow " << i;
  }
  const auto flowOf = [&](const std::string& robot) -> const PlanFlow& {
    for (std::size_t i = 0; i < owners.size(); ++i)
      if (s.problem().team.robot(owners[i]).id == robot) return v.flows[i];
    throw std::logic_error("no flow of " + robot);
  };
  const PlanFlow& r1 = flowOf("r1");
  const PlanFlow& r5 = flowOf("r5");
  ASSERT_EQ(r1.nodes.size(), 5u);
  ASSERT_EQ(r5.nodes.size(), 1u);
  EXPECT_EQ(flowOf("r2").chunk.key(), r1.chunk.key());
  EXPECT_EQ(r5.nodes[0].schema, "ps1_laser");
  // Event 1: r1's nodes on r5, all succeeding, not r1's receive: r5's flow (its laser) is a
  // successful trial, r1's flow is none.
  std::vector<ExecutionOutcome> onR5;
  for (const auto& n : r1.nodes)
    if (n.robot == "r5") onR5.push_back({n.index, "", "", true});
  ASSERT_EQ(onR5.size(), 4u);
  OnlineEvent first = outcomes(onR5);
  first.plan = v.version;
  s.apply(first);
  ASSERT_EQ(s.accommodation().chunkEvidence().size(), 1u);
  EXPECT_EQ(s.accommodation().chunkEvidence().at(r5.chunk.key()).trials, 1u);
  // Event 2: all of r1's nodes, its receive failing: r1's chunk 1 trial, 0 successes; r5's
  // chunk 2 trials, 2 successes; r2's flow (it shares only r5's laser) is none.
  std::vector<ExecutionOutcome> all = onR5;
  for (const auto& n : r1.nodes)
    if (n.robot == "r1") all.push_back({n.index, "", "", false});
  OnlineEvent second = outcomes(all);
  second.plan = v.version;
  s.apply(second);
  const auto& evidence = s.accommodation().chunkEvidence();
  ASSERT_EQ(evidence.size(), 2u);
  EXPECT_EQ(evidence.at(r1.chunk.key()).trials, 1u);
  EXPECT_EQ(evidence.at(r1.chunk.key()).successes, 0u);
  EXPECT_EQ(evidence.at(r5.chunk.key()).trials, 2u);
  EXPECT_EQ(evidence.at(r5.chunk.key()).successes, 2u);
}

TEST(ChunkEvidence, RecordsSurviveReopeningAndAreSharedBySessions) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const Problem p = twoWays();
  std::string key;
  for (int run = 0; run < 2; ++run) {
    OnlineSession s(p, quiet());
    key = chunkOf(s.problem(), schemaServing(s, "r1")).key();
    s.apply(outcomes({{0, "", "", false}, {1, "", "", run == 1}}));
    saveLearned(*openStore(file), s.accommodation());
  }
  const auto repo = openStore(file, StoreAccess::ReadOnly);
  const auto stored = repo->queryStored();
  ASSERT_EQ(stored.size(), 1u);  // stored when first learned about (it came from a repair, not a harvest)
  EXPECT_EQ(stored[0].chunk.key(), key);
  EXPECT_EQ(stored[0].usage.harvested, 1);
  EXPECT_EQ(stored[0].usage.trials, 4);
  EXPECT_EQ(stored[0].usage.successes, 1);
  EXPECT_EQ(repo->records().at(key).trials, 4);
}

TEST(ChunkEvidence, AVersion3RepositoryIsUpgradedWithItsFiguresKept) {
  test::TempDir dir;
  const auto file = dir.path() / "v3.db";
  const Problem p = twoWays();
  const FirstLevelChunk gps = chunkOf(p, "ps_gps");
  {
    const auto repo = openStore(file);
    repo->storeChunks({gps, chunkOf(p, "ps_laser")});
    repo->storeChunks({gps});
    repo->recordUse({gps.key()}, 20);
  }
  {  // back to version 3's layout, as sbcorla wrote it then
    SqliteDatabase db(file);
    db.exec("ALTER TABLE chunks DROP COLUMN trials");
    db.exec("ALTER TABLE chunks DROP COLUMN successes");
    db.exec("UPDATE meta SET value = '3' WHERE key = 'schema_version'");
  }
  {
    const auto old = openStore(file, StoreAccess::ReadOnly);
    EXPECT_EQ(old->schemaVersion(), 3);
    EXPECT_EQ(old->queryStored().front().usage.harvested, 2);
    EXPECT_TRUE(old->records().empty());
  }
  const auto repo = openStore(file);
  EXPECT_EQ(repo->schemaVersion(), LearnedStore::kSchemaVersion);
  const auto stored = repo->queryStored();
  ASSERT_EQ(stored.size(), 2u);
  EXPECT_EQ(stored[0].usage.harvested, 2);
  EXPECT_EQ(stored[0].usage.used, 1);
  EXPECT_EQ(stored[0].usage.lastUsed, 20);
  EXPECT_EQ(stored[0].usage.trials, 0);
  repo->recordOutcomes({{gps, 5, 2}});
  EXPECT_EQ(repo->queryStored()[0].usage.trials, 5);
  EXPECT_EQ(repo->queryStored()[0].usage.successes, 2);
  EXPECT_EQ(repo->chunkCount(), 2u);
  EXPECT_THROW(repo->recordOutcomes({{gps, 1, 2}}), std::invalid_argument);
  EXPECT_EQ(repo->queryStored()[0].usage.trials, 5);  // all or none
  EXPECT_TRUE(repo->integrityOk());
}

TEST(ChunkEvidence, EqualChunksAreOrderedByTheirRecordAndOneUnderTheFloorIsNotPlaced) {
  const Problem p = twoWays();
  const FirstLevelChunk gps = chunkOf(p, "ps_gps"), laser = chunkOf(p, "ps_laser");
  const auto firstPart = [](const ChunkLibrary& l) { return l.relevant()[l.forType(l.types()[0]).front().parts[0]]; };
  {  // no record: equal cost, posterior and size; the key decides (ps_gps < ps_laser)
    const ChunkLibrary l(p, {laser, gps});
    EXPECT_EQ(firstPart(l).key(), gps.key());
  }
  // GPS: 5 trials, 2 successes; k = 10: (10 * 0.95 + 2) / (10 + 5) = 11.5 / 15 = 0.7667.
  const ChunkRanking ranking{{{gps.key(), {5, 2}}}, 10};
  {
    const ChunkLibrary l(p, {gps, laser}, {}, ranking);
    ASSERT_EQ(l.relevant().size(), 2u);
    EXPECT_EQ(firstPart(l).key(), laser.key());
    EXPECT_NEAR(l.posterior(0), 11.5 / 15, 1e-15);
    EXPECT_NEAR(l.posterior(1), 0.95, 1e-15);
    EXPECT_EQ(l.forType(l.types()[0]).size(), 2u);
  }
  {  // min_success 0.8: the GPS chunk (0.7667) is not relevant; 0.75 keeps it, ranked second
    const ChunkLibrary under(twoWays(0.8), {gps, laser}, {}, ranking);
    EXPECT_EQ(under.relevant().size(), 1u);
    EXPECT_EQ(under.rejectedByRecord(), 1u);
    const ChunkLibrary over(twoWays(0.75), {gps, laser}, {}, ranking);
    EXPECT_EQ(over.relevant().size(), 2u);
    EXPECT_EQ(over.rejectedByRecord(), 0u);
  }
  // ECA: with the record and min_success 0.8 both robots are served through the laser.
  const Problem floor = twoWays(0.8);
  ChunkSearchSolver eca(EcaParams{}, false, {gps, laser}, ranking.records);
  const SolveResult r = eca.solve(floor, Termination{});
  ASSERT_TRUE(validate(floor, r.solution).valid());
  EXPECT_EQ(r.figures.assigned.size(), 2u);
  for (const auto& n : r.solution.nodes) EXPECT_EQ(floor.team.schema(n.schema).name, "ps_laser");
  EXPECT_EQ(r.stats.extra.at("chunks_rejected_by_record").get<int>(), 1);
}

TEST(ChunkEvidence, ExportShowsUsageAndImportAcceptsItOrNot) {
  test::TempDir dir;
  const auto from = (dir.path() / "a.db").string(), to = (dir.path() / "b.db").string();
  const Problem p = twoWays();
  const FirstLevelChunk gps = chunkOf(p, "ps_gps");
  {
    const auto repo = openStore(from);
    repo->storeChunks({gps, chunkOf(p, "ps_laser")});
    repo->recordOutcomes({{gps, 4, 3}});
  }
  auto r = test::runCli({"chunks", "list", "--repo", from});
  EXPECT_NE(r.out.find("last used never, trials 4, successes 3"), std::string::npos) << r.out;
  const auto file = (dir.path() / "chunks.json").string();
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", from, "--out", file}).exitCode, 0);
  std::ifstream in(file);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("chunks").at(0).at("usage").at("trials").get<int>(), 4);
  EXPECT_EQ(j.at("chunks").at(0).at("usage").at("harvested").get<int>(), 1);
  r = test::runCli({"chunks", "import", file, "--repo", to});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(openStore(to, StoreAccess::ReadOnly)->records().at(gps.key()).successes, 3);
  auto bare = j;  // a file without usage figures, as older sbcorla wrote them
  for (auto& c : bare.at("chunks")) c.erase("usage");
  const auto bareFile = (dir.path() / "bare.json").string();
  std::ofstream(bareFile) << bare.dump();
  r = test::runCli({"chunks", "import", bareFile, "--repo", (dir.path() / "c.db").string()});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("imported 2 chunks: 2 new"), std::string::npos) << r.out;
}

/// r1 has only a GPS (declared 0.99), type a; r2 the same sensor, type b (its record is apart).
Problem distrusted() {
  auto parsed = parseTeamText(R"(team:
  sensors: {gps: {cost: 1}}
  info_types:
    f1: {about: self}
  schemas:
    - {name: ps_gps, kind: perceptual, sensors: [gps], inputs: [], output: f1, cost: 1, success: 0.99}
  robots:
    - {id: r1, sensors: [gps], type: a}
    - {id: r2, sensors: [gps], type: b}
task: {requires: [f1], min_success: 0.9}
)",
                              "distrusted.yaml");
  return {std::move(parsed.team), *parsed.task};
}

TEST(Forgetting, ADistrustedRobotIsPlannedAgainAfterTheEventsTheFormulaGives) {
  // k = 10, forgetting 0.8. Event 1: r1 fails 3 times, estimate 9.9 / 13 = 0.76 < 0.9. Each
  // later outcomes event multiplies r1's weight by 0.8 first: after event j it is 3 * 0.8^(j-1)
  // trials, estimate 9.9 / (10 + 3 * 0.8^(j-1)): event 5: 9.9 / 11.2288 = 0.8817 (out),
  // event 6: 9.9 / 10.98304 = 0.9014 (served again). Without forgetting r1 stays out.
  for (const double forgetting : {0.8, 1.0}) {
    OnlineParams params = quiet();
    params.accommodation.forgetting = forgetting;
    params.accommodation.optimism = 0;  // the posterior mean alone (Optimism.* below)
    OnlineSession s(distrusted(), params);
    ASSERT_EQ(s.plan().figures.assigned.size(), 2u);
    const RobotId r1 = *s.problem().team.findRobot("r1");
    const SchemaId gps = *s.problem().team.findSchema("ps_gps");
    s.apply(outcomes(std::vector<ExecutionOutcome>(3, {std::nullopt, "r1", "ps_gps", false})));
    EXPECT_NEAR(s.accommodation().estimate(s.problem(), r1, gps), 9.9 / 13, 1e-12);
    EXPECT_EQ(s.plan().figures.assigned.size(), 1u);
    for (int event = 2; event <= 6; ++event) {
      s.apply(outcomes({{std::nullopt, "r2", "ps_gps", true}}));
      const double weight = forgetting == 1 ? 3 : 3 * std::pow(0.8, event - 1);
      EXPECT_NEAR(s.accommodation().estimate(s.problem(), r1, gps), 9.9 / (10 + weight), 1e-12) << event;
      const bool back = forgetting < 1 && event >= 6;
      EXPECT_EQ(s.plan().figures.assigned.size(), back ? 2u : 1u) << "forgetting " << forgetting << ", event " << event;
    }
    ASSERT_TRUE(validate(s.problem(), s.plan().solution).valid());
    // The counts kept are what was observed.
    EXPECT_EQ(s.accommodation().evidence().at({"ps_gps", "a", "r1"}).trials, 3u);
  }
}

TEST(Optimism, ARobotDistrustedOnFewOutcomesIsPlannedAgainAndOneDistrustedOnManyIsNot) {
  // k = 10, GPS declared 0.99, floor 0.9. Two failures of r1: mean 9.9 / 12 = 0.825, out on
  // the mean alone (optimism 0) for good, since it is never planned again. With optimism 1
  // it is planned as 0.825 + sqrt(0.825 * 0.175 / 13) = 0.930 and served; ten successes
  // then make its mean (9.9 + 10) / 22 = 0.9045, over the floor on its own. Ten failures
  // of r2 (type b): mean 9.9 / 20 = 0.495, planned 0.495 + sqrt(0.495 * 0.505 / 21) = 0.604:
  // out with either.
  for (const double optimism : {0.0, 1.0}) {
    OnlineParams params = quiet();
    params.accommodation.optimism = optimism;
    OnlineSession s(distrusted(), params);
    const RobotId r1 = *s.problem().team.findRobot("r1"), r2 = *s.problem().team.findRobot("r2");
    const SchemaId gps = *s.problem().team.findSchema("ps_gps");
    std::vector<ExecutionOutcome> bad(2, {std::nullopt, "r1", "ps_gps", false});
    bad.insert(bad.end(), 10, {std::nullopt, "r2", "ps_gps", false});
    s.apply(outcomes(bad));
    EXPECT_NEAR(s.accommodation().posteriorMean(s.problem(), r1, gps), 0.825, 1e-12);
    const double planned = optimism == 0 ? 0.825 : 0.825 + std::sqrt(0.825 * 0.175 / 13);
    EXPECT_NEAR(s.accommodation().estimate(s.problem(), r1, gps), planned, 1e-12);
    EXPECT_NEAR(s.accommodation().estimate(s.problem(), r2, gps),
                optimism == 0 ? 0.495 : 0.495 + std::sqrt(0.495 * 0.505 / 21), 1e-12);
    const std::vector<RobotId> onlyR1{r1};
    EXPECT_EQ(s.plan().figures.assigned, optimism == 0 ? std::vector<RobotId>{} : onlyR1) << optimism;
    if (optimism == 0) continue;
    s.apply(outcomes(std::vector<ExecutionOutcome>(10, {std::nullopt, "r1", "ps_gps", true})));
    EXPECT_NEAR(s.accommodation().posteriorMean(s.problem(), r1, gps), 19.9 / 22, 1e-12);
    EXPECT_EQ(s.plan().figures.assigned, onlyR1);
    ASSERT_TRUE(validate(s.problem(), s.plan().solution).valid());
  }
}

TEST(Optimism, IsValidatedWithAPreciseMessage) {
  AccommodationParams p;
  p.optimism = -0.5;
  try {
    p.validate();
    FAIL() << "accepted a negative optimism";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "optimism must be in [0, 100], got -0.5");
  }
  p.optimism = 0;
  EXPECT_NO_THROW(p.validate());
}

TEST(Forgetting, IsValidatedWithAPreciseMessage) {
  AccommodationParams p;
  p.forgetting = 1.3;
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "forgetting must be in (0, 1], got 1.3");
  }
  p.forgetting = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.forgetting = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.forgetting = 1;
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace sbcorla
