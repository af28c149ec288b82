// The indexed SCS repository (schema version 3): relevantTo against brute force over teams
// of every application, upgrades of files of versions 1 and 2, usage figures, pruning.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

std::vector<FirstLevelChunk> exampleChunks() {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  const Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  return harvestChunks(p, resolveSolution(p, readSolutionFile(dir / "solution.json")).solution);
}

/// CA's chunks of a generated team (a few orderings: quick, and valid).
std::vector<FirstLevelChunk> caChunks(const Problem& p) {
  auto ca = makeSolver("ca", {{"trials", 3}});
  Termination t;
  t.timeLimit(10);
  return harvestChunks(p, ca->solve(p, t).solution);
}

std::vector<std::string> keysOf(const std::vector<FirstLevelChunk>& chunks) {
  std::vector<std::string> keys;
  for (const auto& c : chunks) keys.push_back(c.key());
  return keys;
}

/// The definition: a required output, and every role playable by some robot of the team.
std::vector<std::string> bruteForceRelevant(const LearnedStore& repo, const Problem& p) {
  std::set<std::string> required;
  for (TypeId t : p.task.required) required.insert(p.team.infoType(t).name);
  std::vector<FirstLevelChunk> out;
  for (const auto& c : repo.query()) {
    if (!required.contains(c.outputType)) continue;
    bool every = true;
    for (std::size_t role = 0; role < c.robotCount() && every; ++role) {
      bool some = false;
      for (RobotId r = 0; r < p.team.robotCount() && !some; ++r)
        some = canPlay(p.team, r, c, static_cast<ChunkRole>(role));
      every = some;
    }
    if (every) out.push_back(c);
  }
  return keysOf(out);
}

/// A repository as sbcorla wrote it at schema version 1 or 2 (their DDL, their columns).
void writeOldRepository(const std::filesystem::path& file, const std::vector<FirstLevelChunk>& chunks, int version) {
  SqliteDatabase db(file);
  db.exec("CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  db.exec(
      "CREATE TABLE chunks (id INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, output_type TEXT NOT NULL, robot_type "
      "TEXT NOT NULL, cost REAL NOT NULL, schemas INTEGER NOT NULL, robots INTEGER NOT NULL, fingerprint TEXT NOT "
      "NULL, body TEXT NOT NULL)");
  db.exec("CREATE INDEX chunks_by_output_and_type ON chunks (output_type, robot_type)");
  db.exec("INSERT INTO meta (key, value) VALUES ('schema_version', '" + std::to_string(version) + "')");
  SqliteStatement insert(db.handle(),
                         "INSERT INTO chunks (key, output_type, robot_type, cost, schemas, robots, fingerprint, body) "
                         "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const auto& c = chunks[i];
    insert.bind(1, version == 1 ? "v1-" + std::to_string(i) : c.key())
        .bind(2, c.outputType)
        .bind(3, c.receiverType())
        .bind(4, c.cost)
        .bind(5, static_cast<std::int64_t>(c.schemaCount()))
        .bind(6, static_cast<std::int64_t>(c.robotCount()))
        .bind(7, c.fingerprint)
        .bind(8, chunkToJson(c).dump());
    insert.step();
    insert.reset();
  }
}

int versionInFile(const std::filesystem::path& file) {
  SqliteDatabase db(file, 30000, true);
  SqliteStatement q(db.handle(), "SELECT value FROM meta WHERE key = 'schema_version'");
  return q.step() ? std::stoi(q.text(0)) : 0;
}

/// Chunks of CA's plans on teams of every application, in one repository.
std::vector<FirstLevelChunk> severalApplications() {
  std::vector<FirstLevelChunk> all;
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (int robots : {6, 9}) {
      for (auto& c : caChunks(generateApplication(app, robots, static_cast<std::uint64_t>(robots))))
        if (std::none_of(all.begin(), all.end(), [&](const FirstLevelChunk& x) { return x.key() == c.key(); }))
          all.push_back(std::move(c));
    }
  return all;
}

TEST(RepositoryIndex, RelevantToEqualsBruteForceOverApplications) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto repo = openStore(file);
  repo->storeChunks(severalApplications());
  ASSERT_GT(repo->chunkCount(), 20u);
  std::size_t nonEmpty = 0, proper = 0;
  for (Application app : {Application::A, Application::B, Application::C, Application::D})
    for (std::uint64_t seed : {3u, 4u}) {
      const Problem p = generateApplication(app, 7, seed);
      const auto expected = bruteForceRelevant(*repo, p);
      EXPECT_EQ(keysOf(repo->relevantTo(p)), expected) << static_cast<int>(app) << " seed " << seed;
      nonEmpty += expected.empty() ? 0 : 1;
      proper += expected.size() < repo->chunkCount() ? 1 : 0;
    }
  EXPECT_GE(nonEmpty, 6u);  // the comparisons are not vacuous: chunks found,
  EXPECT_EQ(proper, 8u);    // and others left out
  // The dissertation's team: a team of none of the applications.
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const Problem d = readProblem(ex / "team.yaml", ex / "task.yaml");
  repo->storeChunks(exampleChunks());
  EXPECT_EQ(keysOf(repo->relevantTo(d)), bruteForceRelevant(*repo, d));
  EXPECT_EQ(repo->relevantTo(d).size(), 3u);
}

TEST(RepositoryIndex, ARoleIsPlayedByOneRobotWithEverySchemaNotByAUnion) {
  test::TempDir dir;
  const auto repo = openStore(dir.path() / "scs.db");
  FirstLevelChunk c;
  c.outputType = "f1";
  c.robotTypes = {"t"};
  c.nodes = {{"a", Role::None, 0, kChunkNoRole}, {"b", Role::None, 0, kChunkNoRole}};
  c.edges = {{0, kChunkOutput, "f1"}, {1, 0, "x"}};
  c.fingerprint = "fp";
  repo->storeChunks({c});
  EXPECT_TRUE(repo->relevantTo({"f1"}, {{"a"}, {"b"}}).empty());  // a on one robot, b on another
  EXPECT_EQ(repo->relevantTo({"f1"}, {{"b", "c", "a"}}).size(), 1u);
  EXPECT_TRUE(repo->relevantTo({"f2"}, {{"a", "b"}}).empty());
  EXPECT_TRUE(repo->relevantTo({"f1"}, {}).empty());  // no robot
}

TEST(RepositoryIndex, UpgradesAVersion2FileInPlaceAndReadsItAsItIsReadOnly) {
  test::TempDir dir;
  const auto file = dir.path() / "old.db";
  auto chunks = severalApplications();
  const auto example = exampleChunks();
  chunks.insert(chunks.end(), example.begin(), example.end());
  writeOldRepository(file, chunks, 2);
  const Problem p = generateApplication(Application::A, 7, 3);
  std::vector<std::string> readOnlyRelevant;
  {
    const auto old = openStore(file, StoreAccess::ReadOnly);
    EXPECT_EQ(old->schemaVersion(), 2);
    EXPECT_EQ(keysOf(old->query()), keysOf(chunks));
    readOnlyRelevant = keysOf(old->relevantTo(p));  // a scan of the bodies
    EXPECT_EQ(readOnlyRelevant, bruteForceRelevant(*old, p));
    EXPECT_EQ(old->queryStored().front().usage.harvested, 0);
  }
  EXPECT_EQ(versionInFile(file), 2);  // untouched
  const auto repo = openStore(file);
  EXPECT_EQ(repo->schemaVersion(), LearnedStore::kSchemaVersion);
  EXPECT_EQ(versionInFile(file), LearnedStore::kSchemaVersion);
  EXPECT_EQ(keysOf(repo->query()), keysOf(chunks));
  EXPECT_EQ(keysOf(repo->relevantTo(p)), readOnlyRelevant);
  EXPECT_EQ(repo->queryStored().front().usage.harvested, 1);  // counted once, never used
  EXPECT_EQ(repo->queryStored().front().usage.used, 0);
  EXPECT_EQ(repo->storeChunks(chunks).added, 0u);
  EXPECT_TRUE(repo->integrityOk());
}

TEST(RepositoryIndex, UpgradesVersion1KeysAndDuplicates) {
  test::TempDir dir;
  const auto file = dir.path() / "old.db";
  auto chunks = exampleChunks();
  auto twice = chunks;
  twice.push_back(chunks[1]);  // as could happen at version 1: one chunk under two keys
  writeOldRepository(file, twice, 1);
  const auto repo = openStore(file);
  EXPECT_EQ(repo->chunkCount(), chunks.size());
  EXPECT_EQ(repo->storeChunks(chunks).added, 0u);  // the keys are today's again
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  EXPECT_EQ(repo->relevantTo(readProblem(ex / "team.yaml", ex / "task.yaml")).size(), 3u);
  EXPECT_TRUE(repo->integrityOk());
}

TEST(RepositoryIndex, RefusesANewerVersionEitherWay) {
  test::TempDir dir;
  const auto file = dir.path() / "new.db";
  writeOldRepository(file, exampleChunks(), LearnedStore::kSchemaVersion + 1);
  EXPECT_THROW(openStore(file), std::runtime_error);
  EXPECT_THROW((openStore(file, StoreAccess::ReadOnly)), std::runtime_error);
}

TEST(RepositoryIndex, CountsHarvestsAndUses) {
  test::TempDir dir;
  const auto repo = openStore(dir.path() / "scs.db");
  const auto chunks = exampleChunks();
  repo->storeChunks(chunks);
  repo->storeChunks({chunks[0]});
  EXPECT_EQ(repo->recordUse({chunks[0].key(), chunks[2].key(), "no such key", chunks[0].key()}, 1700000000), 2u);
  EXPECT_EQ(repo->recordUse({chunks[2].key()}, 1700000100), 1u);
  const auto stored = repo->queryStored();
  ASSERT_EQ(stored.size(), 3u);
  EXPECT_EQ(stored[0].usage.harvested, 2);
  EXPECT_EQ(stored[0].usage.used, 1);
  EXPECT_EQ(stored[0].usage.lastUsed, 1700000000);
  EXPECT_EQ(stored[1].usage.harvested, 1);
  EXPECT_EQ(stored[1].usage.used, 0);
  EXPECT_EQ(stored[1].usage.lastUsed, 0);
  EXPECT_EQ(stored[2].usage.used, 2);
  EXPECT_EQ(stored[2].usage.lastUsed, 1700000100);
  const auto reader = openStore(dir.path() / "scs.db", StoreAccess::ReadOnly);
  EXPECT_THROW(reader->recordUse({chunks[0].key()}), std::logic_error);
}

}  // namespace
}  // namespace sbcorla
