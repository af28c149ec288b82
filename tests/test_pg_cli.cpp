// The command with a PostgreSQL repository (--repo postgresql://...): learn, then solve from
// it, list it; `chunks export` and `import` moving a repository SQLite -> PostgreSQL ->
// SQLite with everything the exchange format holds, usage figures and evidence included
// (issue 34).

#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/pg_scratch.hpp"

namespace sbcorla {
namespace {

class PgCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    const auto server = test::pgTestServer(&why);
    if (!server) GTEST_SKIP() << "no PostgreSQL server for the tests: " << why;
    base_ = *server;
    schema_ = test::uniquePgSchema("cli");
    location_ = test::pgSchemaLocation(base_, schema_);
  }
  void TearDown() override {
    if (!schema_.empty()) test::pgExec(base_, "DROP SCHEMA IF EXISTS " + schema_ + " CASCADE");
  }
  std::string base_, schema_, location_;
};

TEST_F(PgCli, LearnThenSolveFromAPostgresqlRepository) {
  test::TempDir dir;
  const auto spec = test::specExample();
  const std::string team = dir.write("team.yaml", spec.team).string(),
                    task = dir.write("task.yaml", spec.task).string();
  auto r = test::runCli({"learn", "--team", team, "--task", task, "--repo", location_, "-g", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::size_t learned = openStore(location_, StoreAccess::ReadOnly)->chunkCount();
  EXPECT_GT(learned, 0u);
  r = test::runCli({"chunks", "list", "--repo", location_});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(learned) + " chunks"), std::string::npos) << r.out;
  const std::string out = (dir.path() / "eca.json").string();
  r = test::runCli({"solve", "--algo", "eca", "--repo", location_, "--team", team, "--task", task, "--out", out});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::int64_t used = 0;
  for (const StoredChunk& s : openStore(location_, StoreAccess::ReadOnly)->queryStored()) used += s.usage.used;
  EXPECT_GT(used, 0) << "the solve's chunk uses were not counted in the repository";
  // A server that cannot be reached: a clear error naming the location, exit 2.
  r = test::runCli({"chunks", "list", "--repo", "postgresql://u:Secret-9@127.0.0.1:1/db"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("postgresql://u:***@127.0.0.1:1/db"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Secret-9"), std::string::npos) << r.err;
}

TEST_F(PgCli, ExportAndImportMoveARepositoryBetweenTheBackendsAndBack) {
  test::TempDir dir;
  const std::string from = (dir.path() / "from.db").string(), back = (dir.path() / "back.db").string();
  {
    const Problem p = test::dissertation();
    const auto store = openStore(from);
    const auto chunks = harvestChunks(p, test::dissertationSolution(p));
    store->storeLearned(chunks, {{chunks[1], 5, 4}}, harvestCoalitions(p, test::dissertationSolution(p)));
    store->storeChunks({chunks[0], chunks[2]});  // harvested twice
    store->recordUse({chunks[0].key(), chunks[2].key()}, 1700000000);
    store->recordUse({chunks[2].key()}, 1700000100);
    store->addEvidence({{"ps1_gps", "5", "r3", 4, 1}, {"ps_cam", "2", "", 2, 2}, {"ps_cam", "2", "r1", 7, 6}});
  }
  // Every figure and the evidence, to compare the stores.
  const auto figures = [](const std::string& repo) {
    const auto store = openStore(repo, StoreAccess::ReadOnly);
    std::vector<std::vector<std::int64_t>> out;
    for (const StoredChunk& s : store->queryStored())
      out.push_back({s.usage.harvested, s.usage.used, s.usage.lastUsed, s.usage.trials, s.usage.successes});
    std::set<std::tuple<std::string, std::string, std::string, std::int64_t, std::int64_t>> evidence;
    for (const EvidenceRow& e : store->evidence())
      evidence.emplace(e.schema, e.robotType, e.robot, e.trials, e.successes);
    return std::pair(out, evidence);
  };
  const auto exported = [&](const std::string& repo, const std::string& name) {
    const std::string file = (dir.path() / name).string();
    const auto r = test::runCli({"chunks", "export", "--repo", repo, "--out", file});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return file;
  };
  const std::string first = exported(from, "from.json");
  auto r = test::runCli({"chunks", "import", first, "--repo", location_});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string middle = exported(location_, "pg.json");
  r = test::runCli({"chunks", "import", middle, "--repo", back});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string last = exported(back, "back.json");
  // Each import into an empty repository restores the figures, and keeps the order, the
  // bodies, the templates and the evidence: the three exports are the same document.
  EXPECT_EQ(test::readText(middle), test::readText(first));
  EXPECT_EQ(test::readText(last), test::readText(first));
  EXPECT_EQ(figures(location_), figures(from));
  EXPECT_EQ(figures(back), figures(from));
  EXPECT_EQ(figures(from).first.at(2), (std::vector<std::int64_t>{2, 2, 1700000100, 0, 0}));
  EXPECT_EQ(figures(from).second.size(), 3u);
  const auto doc = nlohmann::json::parse(test::readText(last));
  EXPECT_EQ(doc.at("chunks").size(), 3u);
  EXPECT_GT(doc.at("coalitions").size(), 0u);
  EXPECT_EQ(doc.at("chunks").at(1).at("usage").at("trials").get<int>(), 5);
  EXPECT_EQ(doc.at("evidence").size(), 3u);
}

}  // namespace
}  // namespace sbcorla
