// Pruning the SCS repository (hand-built chunks): dominated chunks go, equal costs stay, the
// capacity never takes the last chunk of an (output, receiver's signature) pair, a dry run
// changes nothing; and the command line's prune, list and solve's recorded uses.

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/store_factory.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

/// One receiver running `self`'s schemas (and a helper running `helper`'s when given), for
/// `output`, at `cost`; `tag` makes otherwise equal chunks distinct (the receiver's type name).
FirstLevelChunk chunk(const std::string& output, std::vector<std::string> self, std::vector<std::string> helper,
                      double cost, const std::string& tag = "") {
  FirstLevelChunk c;
  c.outputType = output;
  c.robotTypes = {"t" + tag};  // robot type names play no part in pruning
  if (!helper.empty()) c.robotTypes.push_back("t1");
  for (const auto& s : self) c.nodes.push_back({s, Role::None, 0, kChunkNoRole});
  for (const auto& s : helper) c.nodes.push_back({s, Role::None, 1, kChunkNoRole});
  c.edges.push_back({0, kChunkOutput, output});
  for (std::size_t i = 1; i < c.nodes.size(); ++i) c.edges.push_back({static_cast<std::uint16_t>(i), 0, "x"});
  c.cost = cost;
  c.fingerprint = "fp";
  return c;
}

std::set<std::string> keysIn(const LearnedStore& repo) {
  std::set<std::string> keys;
  for (const auto& c : repo.query()) keys.insert(c.key());
  return keys;
}

TEST(RepositoryPrune, RemovesDominatedChunksOnly) {
  test::TempDir dir;
  const auto repo = openStore(dir.path() / "scs.db");
  const auto cheap = chunk("f1", {"a"}, {"b"}, 3, "1");
  const auto dear = chunk("f1", {"a"}, {"b"}, 5, "2");     // same needs, higher cost: dominated
  const auto equal = chunk("f1", {"a"}, {"b"}, 3, "3");    // equal cost: a duplicate, kept
  const auto swapped = chunk("f1", {"b"}, {"a"}, 9, "4");  // other needs role by role: kept
  const auto otherOut = chunk("f2", {"a"}, {"b"}, 9, "5");
  auto otherDefs = chunk("f1", {"a"}, {"b"}, 9, "6");  // other definitions: not comparable
  otherDefs.fingerprint = "fp2";
  repo->storeChunks({cheap, dear, equal, swapped, otherOut, otherDefs});
  const PruneResult r = repo->prune(std::nullopt, false);
  EXPECT_EQ(r.dominated, std::vector<std::string>{dear.key()});
  EXPECT_TRUE(r.overflow.empty());
  EXPECT_EQ(r.kept, 5u);
  auto expected = std::set<std::string>{cheap.key(), equal.key(), swapped.key(), otherOut.key(), otherDefs.key()};
  EXPECT_EQ(keysIn(*repo), expected);
  EXPECT_TRUE(repo->relevantTo({"f1"}, {{"a", "b"}}).size() == 4u);  // the index follows
  EXPECT_TRUE(repo->integrityOk());
}

TEST(RepositoryPrune, CapacityKeepsTheOnlyWayToServeAPair) {
  test::TempDir dir;
  const auto repo = openStore(dir.path() / "scs.db");
  const auto onlyWay = chunk("f1", {"gps"}, {}, 9);              // the only chunk of (f1, [gps])
  const auto usedOften = chunk("f1", {"odo"}, {"gps"}, 4, "1");  // (f1, [odo]) twice
  const auto neverUsed = chunk("f1", {"odo"}, {"cam"}, 2, "2");
  repo->storeChunks({onlyWay, usedOften, neverUsed});
  repo->recordUse({usedOften.key()}, 1700000000);
  repo->recordUse({usedOften.key()}, 1700000001);
  const PruneResult r = repo->prune(1, false);
  EXPECT_TRUE(r.dominated.empty());
  EXPECT_EQ(r.overflow, std::vector<std::string>{neverUsed.key()});  // the least used of a pair with two
  EXPECT_EQ(r.kept, 2u);
  EXPECT_EQ(r.protectedKept, 1u);
  EXPECT_EQ(keysIn(*repo), (std::set<std::string>{onlyWay.key(), usedOften.key()}));
  // Nothing more can go: each pair has one chunk left.
  const PruneResult again = repo->prune(0, false);
  EXPECT_TRUE(again.overflow.empty());
  EXPECT_EQ(again.protectedKept, 2u);
}

TEST(RepositoryPrune, CapacityOrderIsUsesThenHarvestsThenRecencyThenCost) {
  test::TempDir dir;
  const auto repo = openStore(dir.path() / "scs.db");
  std::vector<FirstLevelChunk> c;
  for (int i = 0; i < 5; ++i) c.push_back(chunk("f1", {"a"}, {"h" + std::to_string(i)}, 10 - i));
  repo->storeChunks(c);
  repo->storeChunks({c[1]});                   // harvested twice
  repo->recordUse({c[2].key()}, 100);          // used, long ago
  repo->recordUse({c[3].key()}, 200);          // used, lately
  const PruneResult r = repo->prune(4, true);  // one goes: c0 (never used, harvested once, dearest of c0 and c4)
  EXPECT_EQ(r.overflow, std::vector<std::string>{c[0].key()});
  EXPECT_EQ(repo->prune(3, true).overflow, (std::vector<std::string>{c[0].key(), c[4].key()}));
  EXPECT_EQ(repo->prune(2, true).overflow, (std::vector<std::string>{c[0].key(), c[4].key(), c[1].key()}));
  EXPECT_EQ(repo->prune(1, true).overflow.back(), c[2].key());  // the older use goes before the newer
  EXPECT_EQ(repo->chunkCount(), 5u);
}

TEST(RepositoryPrune, DryRunChangesNothing) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto repo = openStore(file);
  repo->storeChunks({chunk("f1", {"a"}, {}, 1, "1"), chunk("f1", {"a"}, {}, 2, "2"), chunk("f1", {"b"}, {}, 2)});
  const auto before = keysIn(*repo);
  const PruneResult dry = repo->prune(1, true);
  EXPECT_EQ(dry.dominated.size(), 1u);
  EXPECT_EQ(keysIn(*repo), before);
  const auto r = openStore(file, StoreAccess::ReadOnly);
  EXPECT_EQ(r->prune(1, true).dominated, dry.dominated);  // read-only: a dry run works
  EXPECT_THROW(r->prune(1, false), std::logic_error);
  EXPECT_EQ(repo->prune(1, false).dominated, dry.dominated);  // and is what the real run does
  EXPECT_EQ(repo->chunkCount(), 2u);
}

/// (output, receiver's needs) of a hand-built chunk, and its domination group.
std::pair<std::string, std::string> pairOf(const FirstLevelChunk& c) {
  std::string self;
  for (const auto& n : c.nodes)
    if (n.robot == 0) self += n.schema + ' ';
  return {c.outputType, self};
}

std::string groupOf(const FirstLevelChunk& c) {
  std::string text = c.outputType + '|' + c.fingerprint;
  for (const auto& n : c.nodes) text += '|' + std::to_string(n.robot) + n.schema;
  return text;
}

TEST(RepositoryPrune, NeverLosesAPairOverRandomRepositories) {
  std::size_t dominatedSeen = 0, overflowSeen = 0, protectedSeen = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    std::mt19937_64 rng(seed);
    const auto draw = [&](std::uint64_t n) { return rng() % n; };
    test::TempDir dir;
    const auto repo = openStore(dir.path() / "scs.db");
    std::vector<FirstLevelChunk> chunks;
    const std::vector<std::string> names{"a", "b", "c", "d"};
    for (int i = 0; i < 40; ++i) {
      std::vector<std::string> helper;
      if (draw(2)) helper.push_back(names[draw(4)]);
      auto c = chunk("f" + std::to_string(draw(3)), {names[draw(4)]}, helper, static_cast<double>(draw(5)),
                     std::to_string(i));
      c.fingerprint = draw(4) ? "fp" : "fp2";
      chunks.push_back(c);
    }
    repo->storeChunks(chunks);
    for (int u = 0; u < 30; ++u)
      repo->recordUse({chunks[draw(chunks.size())].key()}, static_cast<std::int64_t>(1000 + draw(50)));
    const std::size_t capacity = draw(12);
    const PruneResult r = repo->prune(capacity, false);
    dominatedSeen += r.dominated.empty() ? 0 : 1;
    overflowSeen += r.overflow.empty() ? 0 : 1;
    protectedSeen += r.protectedKept > 0 ? 1 : 0;
    const auto left = repo->query();
    std::set<std::pair<std::string, std::string>> before, after;
    for (const auto& c : chunks) before.insert(pairOf(c));
    for (const auto& c : left) after.insert(pairOf(c));
    EXPECT_EQ(after, before) << "seed " << seed;  // every pair still served
    EXPECT_EQ(r.kept, left.size());
    EXPECT_EQ(r.dominated.size() + r.overflow.size() + left.size(), chunks.size());
    if (r.protectedKept > 0) {
      EXPECT_EQ(left.size(), capacity + r.protectedKept);
      EXPECT_EQ(left.size(), after.size());  // protected: one chunk per pair
    } else {
      EXPECT_LE(left.size(), capacity);
    }
    // No chunk left is dominated by another left.
    for (const auto& x : left)
      for (const auto& y : left)
        if (groupOf(x) == groupOf(y)) {
          EXPECT_EQ(x.cost, y.cost) << "seed " << seed;
        }
  }
  EXPECT_GE(dominatedSeen, 20u);  // every step was exercised
  EXPECT_GE(overflowSeen, 10u);
  EXPECT_GE(protectedSeen, 10u);
}

TEST(ChunksCommand, PruneListAndSolveRecordUses) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const auto repo = (dir.path() / "scs.db").string();
  const std::vector<std::string> problem{"--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string()};
  std::vector<std::string> harvest{"chunks", "harvest", "--repo", repo, "--solution", (ex / "solution.json").string()};
  harvest.insert(harvest.end(), problem.begin(), problem.end());
  ASSERT_EQ(test::runCli(harvest).exitCode, 0);
  auto r = test::runCli({"chunks", "list", "--repo", repo});
  EXPECT_NE(r.out.find("harvested 1, used 0, last used never"), std::string::npos) << r.out;
  const auto out = (dir.path() / "eca.json").string();
  std::vector<std::string> solve{"solve", "--algo", "eca", "--repo", repo, "--out", out};
  solve.insert(solve.end(), problem.begin(), problem.end());
  r = test::runCli(solve);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::ifstream in(out);
  const auto stats = nlohmann::json::parse(in).at("stats");
  EXPECT_EQ(stats.at("chunk_use").at("recorded").get<int>(), 3) << stats.dump();  // the optimum uses all three
  r = test::runCli({"chunks", "list", "--repo", repo});
  EXPECT_NE(r.out.find("used 1, last used 20"), std::string::npos) << r.out;
  r = test::runCli({"chunks", "prune", "--repo", repo, "--capacity", "1", "--dry-run"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("would remove 0 dominated and 0 beyond the capacity of 1, keeping 3"), std::string::npos)
      << r.out;
  r = test::runCli({"chunks", "prune", "--repo", (dir.path() / "missing.db").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no such repository"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "missing.db"));  // never created
  r = test::runCli({"chunks", "prune", "--help"});
  EXPECT_NE(r.out.find("only chunk left"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace sbcorla
