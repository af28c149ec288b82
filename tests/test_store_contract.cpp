// The contract of a learned store (chunks/learned_store.hpp), run unchanged against every
// registered backend (the fixture: support/store_contract.hpp; more of it in
// test_store_import.cpp): each test gets a fresh scratch location (support/store_locations.hpp)
// and is skipped, with the reason, on a backend that has none here. The chunks and
// templates are real: harvested from the dissertation's optimum and from CA on generated teams.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <set>
#include <thread>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "support/fixtures.hpp"
#include "support/store_contract.hpp"

namespace sbcorla {
namespace {

std::vector<FirstLevelChunk> dissertationChunks() {
  const Problem p = test::dissertation();
  return harvestChunks(p, test::dissertationSolution(p));
}

std::vector<CoalitionTemplate> dissertationTemplates() {
  const Problem p = test::dissertation();
  return harvestCoalitions(p, test::dissertationSolution(p));
}

/// CA's chunks of a generated team (a few orderings: quick, and valid).
std::vector<FirstLevelChunk> caChunks(const Problem& p) {
  return harvestChunks(p, makeSolver("ca", {{"trials", 3}})->solve(p, Termination{}.timeLimit(10)).solution);
}

std::vector<std::string> keysOf(const std::vector<FirstLevelChunk>& chunks) {
  std::vector<std::string> keys;
  for (const auto& c : chunks) keys.push_back(c.key());
  return keys;
}

std::vector<std::string> keysOf(const std::vector<CoalitionTemplate>& templates) {
  std::vector<std::string> keys;
  for (const auto& t : templates) keys.push_back(t.key());
  return keys;
}

/// The definition of relevantTo, over query(): a required output, and every role's needs
/// within some robot's schema names.
std::vector<std::string> bruteForceRelevant(const LearnedStore& store, const std::vector<std::string>& outputs,
                                            const std::vector<std::vector<std::string>>& robots) {
  std::vector<FirstLevelChunk> out;
  for (const auto& c : store.query()) {
    if (std::find(outputs.begin(), outputs.end(), c.outputType) == outputs.end()) continue;
    bool every = true;
    for (std::size_t role = 0; role < c.robotCount() && every; ++role) {
      const auto needs = roleNeeds(c, static_cast<ChunkRole>(role));
      every = std::any_of(robots.begin(), robots.end(), [&](std::vector<std::string> has) {
        std::sort(has.begin(), has.end());
        return std::includes(has.begin(), has.end(), needs.begin(), needs.end());
      });
    }
    if (every) out.push_back(c);
  }
  return keysOf(out);
}

CoalitionFilter acceptingAll(const std::vector<std::string>& required) {
  CoalitionFilter f;
  f.required = required;
  f.definitionsOk = [](const std::string&, const std::string&) { return true; };
  f.playable = [](std::string_view) { return true; };
  return f;
}

/// A chunk for `output` whose receiver runs `self` (and a helper `helper`), at `cost`;
/// `tag` makes otherwise equal chunks distinct.
FirstLevelChunk made(const std::string& output, const std::vector<std::string>& self,
                     const std::vector<std::string>& helper, double cost, const std::string& tag) {
  FirstLevelChunk c;
  c.outputType = output;
  c.robotTypes = {"t" + tag};
  if (!helper.empty()) c.robotTypes.push_back("t1");
  for (const auto& s : self) c.nodes.push_back({s, Role::None, 0, kChunkNoRole});
  for (const auto& s : helper) c.nodes.push_back({s, Role::None, 1, kChunkNoRole});
  c.edges.push_back({0, kChunkOutput, output});
  for (std::size_t i = 1; i < c.nodes.size(); ++i) c.edges.push_back({static_cast<std::uint16_t>(i), 0, "x"});
  c.cost = cost;
  c.fingerprint = "fp";
  return c;
}

TEST_P(StoreContract, ChunksRoundTripEachStoredOnce) {
  const auto chunks = dissertationChunks();
  ASSERT_EQ(chunks.size(), 3u);
  {
    const auto store = open();
    EXPECT_EQ(store->access(), StoreAccess::ReadWrite);
    EXPECT_EQ(store->schemaVersion(), LearnedStore::kSchemaVersion);
    const StoreResult first = store->storeChunks(chunks);
    EXPECT_EQ(first.added, 3u);
    EXPECT_EQ(first.present, 0u);
    const StoreResult again = store->storeChunks(chunks);
    EXPECT_EQ(again.added, 0u);
    EXPECT_EQ(again.present, 3u);
  }
  const auto store = open(StoreAccess::ReadOnly);  // reopened: everything persisted
  EXPECT_EQ(store->chunkCount(), 3u);
  EXPECT_EQ(keysOf(store->query()), keysOf(chunks));  // in the order stored
  const auto stored = store->queryStored();
  ASSERT_EQ(stored.size(), 3u);
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(stored[i].usage.harvested, 2);  // new or present, each store counts
    EXPECT_EQ(stored[i].usage.used, 0);
    if (i > 0) {
      EXPECT_LT(stored[i - 1].id, stored[i].id);
    }
  }
  for (const auto& c : chunks) {
    std::vector<std::string> expected;
    for (const auto& d : chunks)
      if (d.outputType == c.outputType && d.receiverType() == c.receiverType()) expected.push_back(d.key());
    EXPECT_EQ(keysOf(store->query(c.outputType, c.receiverType())), expected);
  }
  EXPECT_TRUE(store->query("no such type").empty());
  EXPECT_TRUE(store->integrityOk());
  EXPECT_NE(store->location().find(location().substr(location().find(':') + 1)), std::string::npos);
}

TEST_P(StoreContract, CoalitionsRoundTripAndServeTheCheapestOfEachShape) {
  const auto templates = dissertationTemplates();
  const auto store = open();
  EXPECT_EQ(store->coalitionCount(), 0u);
  EXPECT_TRUE(store->allCoalitions().empty());
  EXPECT_EQ(store->storeCoalitions(templates).added, templates.size());
  const StoreResult again = store->storeCoalitions(templates);
  EXPECT_EQ(again.added, 0u);
  EXPECT_EQ(again.present, templates.size());
  EXPECT_EQ(store->coalitionCount(), templates.size());
  EXPECT_EQ(keysOf(open(StoreAccess::ReadOnly)->allCoalitions()), keysOf(templates));
  const CoalitionFound found = store->serving(acceptingAll({"f1"}));
  EXPECT_GT(found.templates.size(), 0u);
  EXPECT_EQ(found.kept, found.templates.size());
  for (std::size_t i = 1; i < found.templates.size(); ++i)
    EXPECT_LE(found.templates[i - 1].cost(), found.templates[i].cost());
  // Each candidate's body, read again by id, is the template it describes.
  std::size_t visited = 0;
  store->visitServing(acceptingAll({"f1"}), [&](const CoalitionCandidate& c) {
    ++visited;
    const auto t = store->coalitionById(c.id);
    ASSERT_TRUE(t.has_value());
    EXPECT_DOUBLE_EQ(t->cost(), c.cost);
    EXPECT_EQ(t->servedCount(), c.served);
  });
  EXPECT_EQ(visited, found.kept);
  EXPECT_FALSE(store->coalitionById(-12345).has_value());
  EXPECT_TRUE(store->serving(acceptingAll({"no such type"})).templates.empty());
  EXPECT_EQ(store->pruneSameShape(true), found.sameShape);
}

TEST_P(StoreContract, ABatchThatFailsMidwayStoresNothing) {
  const auto chunks = dissertationChunks();
  const auto store = open();
  store->storeChunks({chunks[0]});
  // The second outcome is impossible: the first (a chunk not stored yet) must not be kept.
  EXPECT_THROW(store->recordOutcomes({{chunks[1], 2, 1}, {chunks[2], 1, 2}}), std::invalid_argument);
  EXPECT_EQ(keysOf(store->query()), keysOf({chunks[0]}));
  EXPECT_TRUE(store->records().empty());
  EXPECT_THROW(store->addEvidence({{"s", "t", "r1", 3, 1}, {"s", "t", "r2", 1, 5}}), std::invalid_argument);
  EXPECT_TRUE(store->evidence().empty());
}

TEST_P(StoreContract, ReadOnlyNeverCreatesNorWrites) {
  EXPECT_FALSE(storeExists(location()));
  EXPECT_THROW(open(StoreAccess::ReadOnly), std::runtime_error);
  EXPECT_FALSE(storeExists(location())) << "a read-only open created the store";
  const auto chunks = dissertationChunks();
  open()->storeChunks(chunks);
  EXPECT_TRUE(storeExists(location()));
  const auto reader = open(StoreAccess::ReadOnly);
  EXPECT_EQ(reader->access(), StoreAccess::ReadOnly);
  EXPECT_TRUE(reader->writable());  // its location could be written: opened read-only by choice
  EXPECT_THROW(reader->storeChunks(chunks), std::logic_error);
  EXPECT_THROW(reader->recordUse({chunks[0].key()}, 5), std::logic_error);
  EXPECT_THROW(reader->recordOutcomes({{chunks[0], 1, 1}}), std::logic_error);
  EXPECT_THROW(reader->storeCoalitions(dissertationTemplates()), std::logic_error);
  EXPECT_THROW(reader->addEvidence({{"s", "t", "r", 1, 1}}), std::logic_error);
  EXPECT_THROW(reader->prune(0, false), std::logic_error);
  EXPECT_NO_THROW((void)reader->prune(0, true));  // a dry run only reads
  EXPECT_EQ(reader->pruneSameShape(true), 0u);
  const auto stored = open(StoreAccess::ReadOnly)->queryStored();
  ASSERT_EQ(stored.size(), chunks.size());
  for (const auto& s : stored) {
    EXPECT_EQ(s.usage.used, 0);
    EXPECT_EQ(s.usage.trials, 0);
  }
  EXPECT_EQ(open(StoreAccess::ReadOnly)->coalitionCount(), 0u);
  EXPECT_TRUE(open(StoreAccess::ReadOnly)->evidence().empty());
}

TEST_P(StoreContract, UsesAreCountedOncePerKeyWithTheirTime) {
  const auto chunks = dissertationChunks();
  const auto store = open();
  store->storeChunks(chunks);
  EXPECT_EQ(store->recordUse({chunks[0].key(), chunks[0].key(), "not a stored key"}, 100), 1u);
  EXPECT_EQ(store->recordUse({chunks[0].key(), chunks[1].key()}, 200), 2u);
  const auto before =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_EQ(store->recordUse({chunks[2].key()}), 1u);
  const auto stored = open(StoreAccess::ReadOnly)->queryStored();
  ASSERT_EQ(stored.size(), 3u);
  EXPECT_EQ(stored[0].usage.used, 2);
  EXPECT_EQ(stored[0].usage.lastUsed, 200);
  EXPECT_EQ(stored[1].usage.used, 1);
  EXPECT_EQ(stored[1].usage.lastUsed, 200);
  EXPECT_EQ(stored[2].usage.used, 1);
  EXPECT_GE(stored[2].usage.lastUsed, before);
  EXPECT_EQ(stored[0].usage.harvested, 1);  // a use is not a harvest
}

TEST_P(StoreContract, OutcomesAddUpAndStoreWhatWasNotStored) {
  const auto chunks = dissertationChunks();
  const auto store = open();
  store->storeChunks({chunks[0]});
  store->recordOutcomes({{chunks[0], 4, 3}});
  store->recordOutcomes({{chunks[0], 2, 1}, {chunks[1], 5, 5}});
  const ChunkRecords records = open(StoreAccess::ReadOnly)->records();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records.at(chunks[0].key()).trials, 6);
  EXPECT_EQ(records.at(chunks[0].key()).successes, 4);
  EXPECT_EQ(records.at(chunks[1].key()).trials, 5);
  const auto stored = store->queryStored();
  ASSERT_EQ(stored.size(), 2u);
  EXPECT_EQ(stored[1].chunk.key(), chunks[1].key());
  EXPECT_EQ(stored[1].usage.harvested, 1);
  EXPECT_EQ(stored[1].usage.successes, 5);
}

TEST_P(StoreContract, EvidenceAccumulatesByRow) {
  const auto store = open();
  EXPECT_TRUE(store->evidence().empty());
  store->addEvidence({{"ps1_gps", "5", "r3", 4, 1}, {"ps1_gps", "5", "", 2, 2}, {"ps_cam", "2", "r1", 0, 0}});
  store->addEvidence({{"ps1_gps", "5", "r3", 3, 3}});
  std::vector<EvidenceRow> rows = open(StoreAccess::ReadOnly)->evidence();
  std::sort(rows.begin(), rows.end(), [](const EvidenceRow& a, const EvidenceRow& b) { return a.robot < b.robot; });
  ASSERT_EQ(rows.size(), 2u);  // a row without trials adds nothing
  EXPECT_EQ(rows[0].robot, "");
  EXPECT_EQ(rows[0].trials, 2);
  EXPECT_EQ(rows[1].schema, "ps1_gps");
  EXPECT_EQ(rows[1].robotType, "5");
  EXPECT_EQ(rows[1].trials, 7);
  EXPECT_EQ(rows[1].successes, 4);
}

TEST_P(StoreContract, PruneRemovesTheDominatedThenTheLeastUsefulBeyondTheCapacity) {
  const auto store = open();
  const auto cheap = made("f1", {"a"}, {"b"}, 3, "1");
  const auto dear = made("f1", {"a"}, {"b"}, 5, "2");    // the same needs, dearer: dominated
  const auto equal = made("f1", {"a"}, {"b"}, 3, "3");   // equal cost: kept
  const auto onlyWay = made("f1", {"gps"}, {}, 9, "4");  // the only chunk of (f1, [gps])
  const auto usedOften = made("f1", {"odo"}, {"x"}, 4, "5");
  const auto neverUsed = made("f1", {"odo"}, {"y"}, 2, "6");
  store->storeChunks({cheap, dear, equal, onlyWay, usedOften, neverUsed});
  store->recordUse({usedOften.key()}, 1700000000);
  const PruneResult dry = store->prune(std::nullopt, true);
  EXPECT_EQ(dry.dominated, std::vector<std::string>{dear.key()});
  EXPECT_EQ(store->chunkCount(), 6u);  // a dry run changes nothing
  const PruneResult r = store->prune(3, false);
  EXPECT_EQ(r.dominated, std::vector<std::string>{dear.key()});
  // Beyond 3: the least useful first, never the last of its (output, receiver's needs) pair.
  EXPECT_EQ(r.overflow, (std::vector<std::string>{equal.key(), neverUsed.key()}));
  EXPECT_EQ(r.kept, 3u);
  EXPECT_EQ(r.protectedKept, 0u);
  std::set<std::string> left;
  for (const auto& c : open(StoreAccess::ReadOnly)->query()) left.insert(c.key());
  EXPECT_EQ(left, (std::set<std::string>{cheap.key(), onlyWay.key(), usedOften.key()}));
  EXPECT_EQ(keysOf(store->relevantTo({"f1"}, {{"a", "b"}})), keysOf({cheap}));
  const PruneResult none = store->prune(0, false);
  EXPECT_TRUE(none.overflow.empty());
  EXPECT_EQ(none.protectedKept, 3u);
}

TEST_P(StoreContract, RelevantToIsTheFilterOfQuery) {
  const auto store = open();
  std::vector<Problem> teams;
  for (const Application app : {Application::A, Application::B, Application::C, Application::D})
    teams.push_back(generateApplication(app, 8, 3));
  for (const Problem& p : teams) store->storeChunks(caChunks(p));
  ASSERT_GT(store->chunkCount(), 10u);
  for (const Problem& p : teams) {
    std::vector<std::string> outputs;
    for (const TypeId t : p.task.required) outputs.push_back(p.team.infoType(t).name);
    std::vector<std::vector<std::string>> robots;
    for (RobotId r = 0; r < p.team.robotCount(); ++r) {
      std::vector<std::string> names;
      for (const SchemaId s : p.team.schemasOf(r)) names.push_back(p.team.schema(s).name);
      robots.push_back(std::move(names));
    }
    const auto expected = bruteForceRelevant(*store, outputs, robots);
    EXPECT_FALSE(expected.empty());
    EXPECT_EQ(keysOf(store->relevantTo(outputs, robots)), expected);
    EXPECT_EQ(keysOf(store->relevantTo(p)), expected);
    // A team missing every schema can play nothing.
    EXPECT_TRUE(store->relevantTo(outputs, {{"no such schema"}}).empty());
  }
}

TEST_P(StoreContract, ReadersInSeveralThreadsAtOnceSeeTheSame) {
  {
    const auto writer = open();
    writer->storeChunks(caChunks(generateApplication(Application::B, 8, 3)));
    writer->storeChunks(dissertationChunks());
    writer->storeCoalitions(dissertationTemplates());
  }
  const auto store = open(StoreAccess::ReadOnly);
  const Problem p = test::dissertation();
  const auto chunks = keysOf(store->relevantTo(p));
  const auto all = keysOf(store->query());
  const auto served = keysOf(store->serving(acceptingAll({"f1"})).templates);
  ASSERT_FALSE(served.empty());
  std::atomic<int> mismatches{0};
  {
    std::vector<std::jthread> readers;
    for (int t = 0; t < 4; ++t)
      readers.emplace_back([&] {
        for (int i = 0; i < 25; ++i) {
          if (keysOf(store->relevantTo(p)) != chunks) ++mismatches;
          if (keysOf(store->query()) != all) ++mismatches;
          if (keysOf(store->serving(acceptingAll({"f1"})).templates) != served) ++mismatches;
          if (store->records().size() != 0) ++mismatches;
        }
      });
  }
  EXPECT_EQ(mismatches.load(), 0);
}

TEST_P(StoreContract, TwoStoresOnOneLocationSeeEachOthersWrites) {
  const auto a = open(), b = open();
  const auto chunks = dissertationChunks();
  a->storeChunks(chunks);
  EXPECT_EQ(b->chunkCount(), chunks.size());
  EXPECT_EQ(b->storeChunks(chunks).present, chunks.size());
  b->storeCoalitions(dissertationTemplates());
  EXPECT_EQ(a->coalitionCount(), dissertationTemplates().size());
  EXPECT_FALSE(a->serving(acceptingAll({"f1"})).templates.empty());
  a->addEvidence({{"s", "t", "r", 2, 1}});
  EXPECT_EQ(b->evidence().size(), 1u);
  b->recordUse({chunks[0].key()}, 50);
  EXPECT_EQ(a->queryStored().front().usage.used, 1);
}

std::string backendName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name;
  for (const char c : info.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::ValuesIn(storeBackends()), backendName);

}  // namespace
}  // namespace sbcorla
