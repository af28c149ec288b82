// Rows of a repository an older or foreign writer left (issue 36, part 1's leftovers): a
// chunk or template body that is not even parseable, or whose fields have the wrong type,
// is skipped by every search with a warning and a count, never a crash; `chunks list` skips
// it with a warning, `chunks export` refuses naming it (or skips it with --skip-unreadable).
// Coalition templates are checked as chunks are: refused on import naming the template and
// the rule, skipped by ECA3 when read. Every repository passes PRAGMA integrity_check
// afterwards and every search runs on it.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/coalition_search.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"
#include "support/repository_health.hpp"

namespace sbcorla {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

fs::path harvested(const fs::path& file) {
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const auto r =
      test::runCli(with({"chunks", "harvest", "--repo", file.string(), "--solution", (ex / "solution.json").string()},
                        test::dissertationProblemArgs()));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return file;
}

std::int64_t rowOf(SqliteDatabase& db, const std::string& sql) {
  SqliteStatement q(db.handle(), sql);
  EXPECT_TRUE(q.step()) << sql;
  return q.integer(0);
}

void setBody(SqliteDatabase& db, const char* table, std::int64_t id, const std::string& body) {
  SqliteStatement q(db.handle(), std::string("UPDATE ") + table + " SET body = ? WHERE id = ?");
  q.bind(1, body).bind(2, id).step();
}

TEST(StoredRows, UnreadableChunkRowsAreSkippedBySearchesWarnedByListAndNamedByExport) {
  // A row whose body is not JSON made every read fail (exit 2); a search must go on without it.
  const test::TempDir dir;
  const fs::path repo = harvested(dir.path() / "r.db");
  const std::string r = repo.string();
  std::int64_t deep = 0, wrongType = 0, notJson = 0;
  {
    SqliteDatabase db(repo);
    deep = rowOf(db, "SELECT id FROM chunks WHERE robot_type = '6'");
    wrongType = rowOf(db, "SELECT id FROM chunks WHERE robot_type = '4'");
    setBody(db, "chunks", deep, std::string(100000, '['));  // would overflow the parser's stack
    setBody(db, "chunks", wrongType, R"({"output": 5, "robot_types": "4", "nodes": {}, "edges": 1})");
    db.exec(
        "INSERT INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body) VALUES "
        "('foreign', 'f1', '5', 1, 1, 1, '0000000000000000', 'not json at all')");
    notJson = db.lastInsertRowid();
  }
  const std::vector<std::string> rows = {"chunk row " + std::to_string(deep), "chunk row " + std::to_string(wrongType),
                                         "chunk row " + std::to_string(notJson)};
  // The API: the searches' reads skip them and say which; the others name the first.
  const Problem p = test::dissertation();
  const auto store = openStore(r, StoreAccess::ReadOnly);
  SkippedRows skipped;
  EXPECT_EQ(store->relevantTo(p, &skipped).size(), 1u);
  ASSERT_EQ(skipped.size(), 2u);  // the foreign row is not indexed: never a candidate
  EXPECT_EQ(skipped[0].table, "chunks");
  EXPECT_EQ(skipped[0].id, std::min(deep, wrongType));
  skipped.clear();
  EXPECT_EQ(store->queryStored(std::nullopt, std::nullopt, &skipped).size(), 1u);
  EXPECT_EQ(skipped.size(), 3u);
  try {
    (void)store->queryStored();
    ADD_FAILURE() << "an unreadable row was read";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "cannot be read")) << e.what();
  }
  std::vector<std::string> warnings;
  ChunkSearchSolver eca(EcaParams{}, false, store);
  eca.setHooks({[&](const std::string& w) { warnings.push_back(w); }, {}});
  const SolveResult solved = eca.solve(p, Termination{});
  EXPECT_TRUE(validate(p, solved.solution).valid());
  EXPECT_EQ(solved.stats.extra["chunks_rejected_malformed"], 2);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], rows[0]) || contains(warnings[0], rows[1])) << warnings[0];

  // The command: each search warns, counts, and serves what the readable chunk serves.
  for (const std::string& algo : std::vector<std::string>{"eca", "era", "eca2"}) {
    const fs::path plan = dir.path() / (algo + ".json");
    const auto res = test::solveWith(algo, repo, plan);
    ASSERT_EQ(res.exitCode, 0) << algo << ": " << res.err;
    EXPECT_TRUE(contains(res.err, "warning: 2 of the 3 chunks read are not chunks harvesting makes")) << res.err;
    EXPECT_TRUE(contains(res.err, rows[0]) && contains(res.err, rows[1])) << res.err;
    const auto stats = nlohmann::json::parse(test::readText(plan))["stats"];
    const auto& figures = algo == "eca2" ? stats["eca"] : stats;
    EXPECT_EQ(figures["chunks_rejected_malformed"], 2) << algo << ": " << stats.dump();
  }
  const auto online =
      test::runCliWithInput(with({"online", "--repo", r, "--algo", "eca", "--improve-seconds", "0.2", "--brief"},
                                 test::dissertationProblemArgs()),
                            "{\"event\":\"leave\",\"robot\":\"r4\"}\n");
  EXPECT_EQ(online.exitCode, 0) << online.err;
  // `chunks list` shows what it can read and names the rest.
  auto res = test::runCli({"chunks", "list", "--repo", r});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  EXPECT_TRUE(contains(res.out, "1 chunks (3 stored rows that cannot be read skipped)")) << res.out;
  for (const std::string& row : rows) EXPECT_TRUE(contains(res.err, "warning: " + r + ": " + row)) << res.err;
  // An export is a copy: it refuses, naming the rows, unless told to leave them out.
  const fs::path exported = dir.path() / "x.json";
  res = test::runCli({"chunks", "export", "--repo", r, "--out", exported.string()});
  EXPECT_EQ(res.exitCode, 2) << res.err;
  EXPECT_TRUE(contains(res.err, "3 stored rows cannot be read, nothing exported")) << res.err;
  for (const std::string& row : rows) EXPECT_TRUE(contains(res.err, row)) << res.err;
  EXPECT_FALSE(fs::exists(exported));
  res = test::runCli({"chunks", "export", "--repo", r, "--out", exported.string(), "--skip-unreadable"});
  ASSERT_EQ(res.exitCode, 0) << res.err;
  const auto exchange = service::parseChunkExchange(test::readText(exported), exported.string());
  EXPECT_EQ(exchange.chunks.size(), 1u);
  EXPECT_EQ(exchange.coalitions.size(), 11u);
  const fs::path clean = dir.path() / "clean.db";
  EXPECT_EQ(test::runCli({"chunks", "import", exported.string(), "--repo", clean.string()}).exitCode, 0);
  // Writes never parse stored bodies: the repository still takes what is learned.
  EXPECT_EQ(harvested(repo), repo);
  test::expectHealthy(repo, "with unreadable chunk rows");
  test::expectHealthy(clean, "the clean copy");
}

/// A template's body with an edge back along its first edge (a cycle); empty when it has none.
std::string withCycle(const std::string& body) {
  CoalitionTemplate t = coalitionFromText(body);
  if (t.graph.edges.empty()) return "";
  const ChunkEdge e = t.graph.edges.front();
  t.graph.edges.push_back({e.to, e.from, e.info});
  return coalitionToText(t);
}

TEST(StoredRows, UnreadableAndDefectiveTemplatesAreSkippedByEca3AndTheCheapestTableCopes) {
  const test::TempDir dir;
  const fs::path repo = harvested(dir.path() / "r.db");
  const std::string r = repo.string();
  std::vector<std::int64_t> unreadable, cyclic;
  {
    SqliteDatabase db(repo);
    std::vector<std::pair<std::int64_t, std::string>> bodies;
    {
      SqliteStatement q(db.handle(), "SELECT id, body FROM coalitions ORDER BY id");
      while (q.step()) bodies.emplace_back(q.integer(0), q.text(1));
    }
    ASSERT_EQ(bodies.size(), 11u);
    // Every template broken, one way or the other, so that every one a packing lays is bad.
    for (const auto& [id, body] : bodies) {
      const std::string cycle = withCycle(body);
      if (!cycle.empty() && cyclic.size() <= unreadable.size()) {
        setBody(db, "coalitions", id, cycle);
        cyclic.push_back(id);
      } else {
        setBody(db, "coalitions", id, id % 2 ? "garbage" : "a|b|c");
        unreadable.push_back(id);
      }
    }
    ASSERT_FALSE(cyclic.empty());
  }
  const Problem p = test::dissertation();
  const auto store = openStore(r, StoreAccess::ReadOnly);
  std::vector<std::string> warnings;
  Eca3Params params;
  params.orderings = 8;
  CoalitionSearchSolver eca3(params, store);
  eca3.setHooks({[&](const std::string& w) { warnings.push_back(w); }, {}});
  const SolveResult solved = eca3.solve(p, Termination{});
  EXPECT_TRUE(validate(p, solved.solution).valid());
  EXPECT_TRUE(solved.figures.complete);  // CA serves them all
  EXPECT_GT(solved.stats.extra["templates_rejected_malformed"].get<int>(), 0);
  EXPECT_EQ(solved.stats.extra["template_assigned"], 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "coalition templates were skipped")) << warnings[0];
  // Given in memory, a defective template is skipped and counted too.
  CoalitionSearchSolver given(
      params,
      {coalitionFromText(withCycle(coalitionToText(harvestCoalitions(p, test::dissertationSolution(p)).front())))});
  EXPECT_EQ(given.solve(p, Termination{}).stats.extra["templates_rejected_malformed"], 1);

  auto res = test::solveWith("eca3", repo, dir.path() / "eca3.json");
  ASSERT_EQ(res.exitCode, 0) << res.err;
  EXPECT_TRUE(contains(res.err, "coalition templates were skipped")) << res.err;
  EXPECT_TRUE(contains(res.out, "5 of 5 robots assigned")) << res.out;
  // The export names the unreadable rows; the defective ones it writes are refused on import.
  const fs::path exported = dir.path() / "x.json";
  res = test::runCli({"chunks", "export", "--repo", r, "--out", exported.string()});
  EXPECT_EQ(res.exitCode, 2) << res.err;
  EXPECT_TRUE(contains(res.err, "coalition row " + std::to_string(unreadable.front()) + " cannot be read")) << res.err;
  res = test::runCli({"chunks", "export", "--repo", r, "--out", exported.string(), "--skip-unreadable"});
  ASSERT_EQ(res.exitCode, 0) << res.err;
  res = test::runCli({"chunks", "import", exported.string(), "--repo", (dir.path() / "other.db").string()});
  EXPECT_EQ(res.exitCode, 2) << res.err;
  EXPECT_TRUE(contains(res.err, "its edges form a cycle")) << res.err;
  EXPECT_FALSE(fs::exists(dir.path() / "other.db"));
  // A writer rebuilding the table of the cheapest (an older sbcorla emptied it) copes with
  // bodies it cannot read, and every search still runs.
  { SqliteDatabase(repo).exec("DELETE FROM coalition_cheapest"); }
  EXPECT_EQ(harvested(repo), repo);
  test::expectHealthy(repo, "with broken templates");
}

TEST(StoredRows, HarvestedTemplatesPassTheRules) {
  // The rules must not refuse what harvesting makes: on random valid plans (partners without
  // sensors, whose robot type is "", among them) and on CA's plans of every application.
  std::size_t emptyTypes = 0;
  for (std::uint64_t stream = 0; stream < 40; ++stream) {
    Rng rng(3000 + stream);
    const Problem p = test::randomProblem(rng);
    const TeamSolution s = test::randomValidSolution(p, rng, 4);
    ASSERT_TRUE(validate(p, s).valid());
    for (const FirstLevelChunk& c : harvestChunks(p, s)) EXPECT_EQ(chunkDefect(c), std::nullopt) << c.key();
    for (const CoalitionTemplate& t : harvestCoalitions(p, s)) {
      EXPECT_EQ(coalitionDefect(t), std::nullopt) << t.key();
      emptyTypes += std::count(t.graph.robotTypes.begin(), t.graph.robotTypes.end(), "") > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(emptyTypes, 0u);
  const Problem d = test::dissertation();
  for (const CoalitionTemplate& t : harvestCoalitions(d, test::dissertationSolution(d)))
    EXPECT_EQ(coalitionDefect(t), std::nullopt) << coalitionToText(t);
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (int robots : {6, 12}) {
      const Problem p = generateApplication(app, robots, 3);
      CaParams ca;
      ca.trials = 20;
      const SolveResult plan = CaSolver(ca).solve(p, Termination{});
      ASSERT_TRUE(validate(p, plan.solution).valid());
      std::size_t checked = 0;
      for (const CoalitionTemplate& t : harvestCoalitions(p, plan.solution)) {
        EXPECT_EQ(coalitionDefect(t), std::nullopt) << coalitionToText(t);
        ++checked;
      }
      EXPECT_GT(checked, 0u);
    }
}

TEST(StoredRows, TemplatesRoundTripThroughBothFormatsAndCorruptOnesAreRefusedOnImport) {
  const test::TempDir dir;
  const fs::path repo = harvested(dir.path() / "r.db");
  const std::string r = repo.string();
  const fs::path json = dir.path() / "x.json", text = dir.path() / "x.txt";
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", r, "--out", json.string()}).exitCode, 0);
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", r, "--format", "text", "--out", text.string()}).exitCode, 0);
  for (const fs::path& from : {json, text}) {
    const fs::path copy = dir.path() / (from.extension().string().substr(1) + ".db");
    const auto res = test::runCli({"chunks", "import", from.string(), "--repo", copy.string()});
    ASSERT_EQ(res.exitCode, 0) << res.err;
    EXPECT_TRUE(contains(res.out, "imported 11 coalition templates: 11 new")) << res.out;
    const auto a = openStore(r, StoreAccess::ReadOnly), b = openStore(copy.string(), StoreAccess::ReadOnly);
    std::vector<std::string> keysA, keysB;  // the text format orders edges its own way: the same keys
    for (const CoalitionTemplate& t : a->allCoalitions()) keysA.push_back(t.key());
    for (const CoalitionTemplate& t : b->allCoalitions()) keysB.push_back(t.key());
    EXPECT_EQ(keysA, keysB);
    test::expectHealthy(copy, "imported from " + from.string());
  }

  const nlohmann::json doc = nlohmann::json::parse(test::readText(json));
  std::size_t pair = 0;  // a template with two roles or more
  while (pair < doc["coalitions"].size() && doc["coalitions"][pair]["robot_types"].size() < 2) ++pair;
  ASSERT_LT(pair, doc["coalitions"].size());
  ASSERT_FALSE(doc["coalitions"][pair]["edges"].empty());
  struct Corruption {
    const char* rule;
    std::function<void(nlohmann::json&)> apply;
  };
  const std::vector<Corruption> corruptions = {
      {"its edges form a cycle",
       [](nlohmann::json& t) {
         const nlohmann::json e = t["edges"][0];
         t["edges"].push_back({{"from", e["to"]}, {"to", e["from"]}, {"info", e["info"]}});
       }},
      {"node 0 feeds itself",
       [](nlohmann::json& t) {
         t["edges"].push_back({{"from", 0}, {"to", 0}, {"info", "f1"}});
       }},
      {"out of range", [](nlohmann::json& t) { t["edges"][0]["to"] = 99; }},
      {"fingerprint must be 16 lower-case hex digits", [](nlohmann::json& t) { t["fingerprint"] = "zz"; }},
      {"cost must be finite and >= 0", [](nlohmann::json& t) { t["cost"] = -1; }},
      {"no goals", [](nlohmann::json& t) { t["goals"] = nlohmann::json::array(); }},
      {"crosses roles",
       [](nlohmann::json& t) {
         auto& g = t["goals"][0];
         g["robot"] = (t["nodes"][g["node"].get<std::size_t>()]["robot"].get<int>() + 1) %
                      static_cast<int>(t["robot_types"].size());
       }},
      {"has no path to a goal",
       [](nlohmann::json& t) {
         t["nodes"].push_back({{"schema", "ps1_gps"}, {"robot", 0}});
         t["schemas"] = t["nodes"].size();
       }},
      {"unknown key 'extra'", [](nlohmann::json& t) { t["extra"] = 1; }},
      {"unknown key 'weight'", [](nlohmann::json& t) { t["goals"][0]["weight"] = 1; }},
  };
  const std::string before = test::readText(repo);
  for (const Corruption& c : corruptions) {
    nlohmann::json bad = doc;
    c.apply(bad["coalitions"][pair]);
    const fs::path file = dir.write("bad.json", bad.dump(1));
    const auto res = test::runCli({"chunks", "import", file.string(), "--repo", r});
    EXPECT_EQ(res.exitCode, 2) << c.rule << ": " << res.err;
    EXPECT_TRUE(contains(res.err, "coalition " + std::to_string(pair))) << c.rule << ": " << res.err;
    EXPECT_TRUE(contains(res.err, c.rule)) << c.rule << ": " << res.err;
    EXPECT_EQ(test::readText(repo), before) << c.rule;  // nothing of the import, chunks included
  }
  // The text format names the line of the template's end.
  std::string txt = test::readText(text);
  const std::size_t header = txt.find("$coalition 0 ");
  ASSERT_NE(header, std::string::npos);
  const std::size_t fp = txt.find("fingerprint ", header) + std::string("fingerprint ").size();
  txt.replace(fp, 16, "ZZZZZZZZZZZZZZZZ");
  const fs::path badText = dir.write("bad.txt", txt);
  const auto res = test::runCli({"chunks", "import", badText.string(), "--repo", r});
  EXPECT_EQ(res.exitCode, 2) << res.err;
  EXPECT_TRUE(contains(res.err, badText.string() + ":")) << res.err;
  EXPECT_TRUE(contains(res.err, "the coalition template is not one harvesting makes: its fingerprint")) << res.err;
  EXPECT_EQ(test::readText(repo), before);
  test::expectHealthy(repo, "after the refused imports");
}

}  // namespace
}  // namespace sbcorla
