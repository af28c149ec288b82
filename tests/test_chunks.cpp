// Harvesting (Algorithm 4) on the dissertation's hand-built solution: exactly the chunks
// worked out by hand; robot-independent form; identical chunks once; fingerprints follow
// the definitions.

#include <gtest/gtest.h>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/util/random.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

struct Example {
  Problem problem;
  TeamSolution solution;
};

Example dissertation() {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  auto resolved = resolveSolution(p, readSolutionFile(dir / "solution.json"));
  return {std::move(p), std::move(resolved.solution)};
}

std::vector<std::string> describe(const FirstLevelChunk& c) {
  std::vector<std::string> out;
  for (const auto& n : c.nodes) {
    std::string s = n.schema;
    if (n.role != Role::None) s += n.role == Role::Send ? ".send" : ".receive";
    s += "@" + std::to_string(n.robot);
    if (n.about != kChunkNoRole) s += "~" + std::to_string(n.about);
    out.push_back(s);
  }
  return out;
}

TEST(Harvest, DissertationSolutionGivesTheHandWorkedChunks) {
  const Example ex = dissertation();
  const auto chunks = harvestChunks(ex.problem, ex.solution);
  // Five goal edges, three distinct chunks: r3 and r4 (GPS) give the same one, and so do
  // r1 and r2 (helped by r5, which itself is helped by r3).
  ASSERT_EQ(chunks.size(), 3u);

  const auto& gps = chunks[0];
  EXPECT_EQ(gps.outputType, "f1");
  EXPECT_EQ(gps.robotTypes, (std::vector<std::string>{"5"}));
  EXPECT_EQ(describe(gps), (std::vector<std::string>{"ps1_gps@0"}));
  EXPECT_NEAR(gps.cost, 3.0, 1e-9);  // ps1_gps 1 + gps 2

  const auto& viaTeammate = chunks[1];  // r5 (type 4) derives its position from r3's
  EXPECT_EQ(viaTeammate.robotTypes, (std::vector<std::string>{"4", "5"}));
  EXPECT_EQ(describe(viaTeammate),
            (std::vector<std::string>{"ps4@0~1", "cs_own.receive@0~1", "cs_own.send@1", "ps1_gps@1", "ps5@0~1"}));
  ASSERT_EQ(viaTeammate.edges.size(), 5u);
  EXPECT_EQ(viaTeammate.edges.back().to, kChunkOutput);
  EXPECT_NEAR(viaTeammate.cost, 8.0, 1e-9);  // 1 + 0.5 + 0.5 + 1 + 1, gps 2, camera 2

  const auto& helped = chunks[2];  // r1 (type 6) receives its position from r5 (type 4)
  EXPECT_EQ(helped.receiverType(), "6");
  EXPECT_EQ(helped.robotTypes, (std::vector<std::string>{"6", "4", "5"}));
  EXPECT_EQ(describe(helped),
            (std::vector<std::string>{"cs_other.receive@0", "cs_other.send@1~0", "ps3@1~0", "ps4@1~2",
                                      "cs_own.receive@1~2", "cs_own.send@2", "ps1_gps@2", "ps5@1~2", "ps5@1~0"}));
  EXPECT_EQ(helped.schemaCount(), 9u);
  EXPECT_EQ(helped.robotCount(), 3u);
  EXPECT_NEAR(helped.cost, 11.0, 1e-9);  // 7 for the schemas, camera 2 on r5, gps 2 on r3
}

TEST(Harvest, IndependentOfNodeIdsAndEdgeOrder) {
  const Example ex = dissertation();
  const auto reference = harvestChunks(ex.problem, ex.solution);
  Rng rng(3);
  for (int round = 0; round < 10; ++round) {
    // Renumber the nodes and shuffle the edges (keeping goal edges' relative order).
    TeamSolution s;
    std::vector<std::uint32_t> perm(ex.solution.nodes.size());
    for (std::uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
    rng.shuffle(perm);
    std::vector<std::uint32_t> where(perm.size());
    for (std::uint32_t i = 0; i < perm.size(); ++i) where[perm[i]] = i;
    for (auto old : perm) s.nodes.push_back(ex.solution.nodes[old]);
    std::vector<SolutionEdge> local, goals;
    for (auto e : ex.solution.edges) {
      e.from.index = where[e.from.index];
      if (!e.to.isGoal()) e.to.index = where[e.to.index];
      (e.to.isGoal() ? goals : local).push_back(e);
    }
    rng.shuffle(local);
    s.edges = local;
    s.edges.insert(s.edges.end(), goals.begin(), goals.end());
    const auto chunks = harvestChunks(ex.problem, s);
    ASSERT_EQ(chunks.size(), reference.size());
    for (std::size_t i = 0; i < chunks.size(); ++i) EXPECT_EQ(chunks[i].key(), reference[i].key());
  }
}

TEST(Harvest, FingerprintFollowsTheDefinitionsUsed) {
  const Example ex = dissertation();
  const Team& t = ex.problem.team;
  const auto base = definitionFingerprint(t, {*t.findSchema("ps1_gps")});
  EXPECT_EQ(base, definitionFingerprint(t, {*t.findSchema("ps1_gps")}));
  EXPECT_NE(base, definitionFingerprint(t, {*t.findSchema("ps1_laser")}));
  // The same schema with another cost, or another sensor cost, is another definition.
  auto changed = [&](auto edit) {
    Team u;
    for (auto s : t.sensors()) {
      edit.sensor(s);
      u.addSensor(s);
    }
    for (const auto& ty : t.infoTypes()) u.addInfoType(ty);
    for (auto sc : t.schemas()) {
      edit.schema(sc);
      u.addSchema(sc);
    }
    return definitionFingerprint(u, {*u.findSchema("ps1_gps")});
  };
  struct SchemaCost {
    void sensor(Sensor&) {}
    void schema(Schema& s) {
      if (s.name == "ps1_gps") s.cost = 1.25;
    }
  };
  struct GpsCost {
    void sensor(Sensor& s) {
      if (s.name == "gps") s.cost = 2.5;
    }
    void schema(Schema&) {}
  };
  struct Unrelated {
    void sensor(Sensor& s) {
      if (s.name == "laser") s.cost = 9;
    }
    void schema(Schema& s) {
      if (s.name == "ms") s.cost = 9;
    }
  };
  EXPECT_NE(base, changed(SchemaCost{}));
  EXPECT_NE(base, changed(GpsCost{}));
  EXPECT_EQ(base, changed(Unrelated{}));
}

TEST(Harvest, RefusesAnInvalidSolution) {
  Example ex = dissertation();
  ex.solution.edges.erase(ex.solution.edges.begin() + 2);  // unfeeds a node
  EXPECT_THROW(harvestChunks(ex.problem, ex.solution), std::invalid_argument);
  EXPECT_TRUE(harvestChunks(ex.problem, TeamSolution{}).empty());
}

}  // namespace
}  // namespace sbcorla
