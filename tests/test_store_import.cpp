// The learned store's contract for an import (LearnedStore::importLearned), run against every
// backend with the rest of the contract (test_store_contract.cpp instantiates the suite):
// a round trip into a fresh store keeps every figure, the evidence and the templates; an
// import into a store that has some of it merges by the documented rule; a bad figure
// stores nothing.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

#include "sbcorla/chunks/harvest.hpp"
#include "support/fixtures.hpp"
#include "support/store_contract.hpp"

namespace sbcorla {
namespace {

struct Learned {
  std::vector<FirstLevelChunk> chunks;
  std::vector<CoalitionTemplate> templates;
};

Learned dissertationLearned() {
  const Problem p = test::dissertation();
  return {harvestChunks(p, test::dissertationSolution(p)), harvestCoalitions(p, test::dissertationSolution(p))};
}

/// What an export takes of a store: its chunks with their figures.
std::vector<ChunkWithUsage> withUsage(const LearnedStore& store) {
  std::vector<ChunkWithUsage> out;
  for (const StoredChunk& s : store.queryStored()) out.push_back({s.chunk, s.usage});
  return out;
}

using Figures = std::tuple<std::string, std::int64_t, std::int64_t, std::int64_t, std::int64_t, std::int64_t>;

/// The chunks in storage order, each with its figures (the row ids differ between stores).
std::vector<Figures> figuresOf(const LearnedStore& store) {
  std::vector<Figures> out;
  for (const StoredChunk& s : store.queryStored()) {
    const ChunkUsage& u = s.usage;
    out.emplace_back(s.chunk.key(), u.harvested, u.used, u.lastUsed, u.trials, u.successes);
  }
  return out;
}

std::set<std::tuple<std::string, std::string, std::string, std::int64_t, std::int64_t>> evidenceOf(
    const LearnedStore& store) {
  std::set<std::tuple<std::string, std::string, std::string, std::int64_t, std::int64_t>> out;
  for (const EvidenceRow& e : store.evidence()) out.emplace(e.schema, e.robotType, e.robot, e.trials, e.successes);
  return out;
}

std::vector<std::pair<std::string, std::int64_t>> recordsOf(const LearnedStore& store) {
  std::vector<std::pair<std::string, std::int64_t>> out;
  for (const auto& [key, r] : store.records()) out.emplace_back(key, r.trials * 1000 + r.successes);
  return out;
}

std::vector<std::string> templateKeys(const LearnedStore& store) {
  std::vector<std::string> out;
  for (const CoalitionTemplate& t : store.allCoalitions()) out.push_back(t.key());
  return out;
}

/// A store with harvests, uses, outcomes, evidence and templates.
void fill(LearnedStore& store, const Learned& l) {
  store.storeLearned(l.chunks, {{l.chunks[1], 5, 4}}, l.templates);
  store.storeChunks({l.chunks[0], l.chunks[0]});  // harvested 3
  store.recordUse({l.chunks[0].key(), l.chunks[2].key()}, 100);
  store.recordUse({l.chunks[0].key()}, 250);
  store.recordOutcomes({{l.chunks[2], 3, 0}});
  store.addEvidence({{"ps1_gps", "5", "r3", 4, 1}, {"ps_cam", "2", "", 2, 2}, {"ps_cam", "2", "r1", 7, 6}});
}

TEST_P(StoreContract, AnImportIntoAFreshStoreReproducesEveryFigureTheEvidenceAndTheTemplates) {
  const Learned l = dissertationLearned();
  const auto from = open();
  fill(*from, l);
  const test::ScratchStore other(GetParam());
  ASSERT_TRUE(other.available()) << other.why();
  const auto to = openStore(other.location());
  const LearnedResult r = to->importLearned(withUsage(*from), from->allCoalitions(), from->evidence());
  EXPECT_EQ(r.chunks.added, l.chunks.size());
  EXPECT_EQ(r.coalitions.added, l.templates.size());
  EXPECT_EQ(figuresOf(*to), figuresOf(*from));
  EXPECT_EQ(std::get<1>(figuresOf(*to).front()), 3);
  EXPECT_EQ(recordsOf(*to), recordsOf(*from));
  EXPECT_EQ(evidenceOf(*to), evidenceOf(*from));
  EXPECT_EQ(templateKeys(*to), templateKeys(*from));
  EXPECT_TRUE(to->integrityOk());
  // Chunks with nothing to tell (harvested 0 included) are stored as they are.
  const test::ScratchStore third(GetParam());
  const auto bare = openStore(third.location());
  bare->importLearned({{l.chunks[0], {}}}, {}, {});
  EXPECT_EQ(figuresOf(*bare), (std::vector<Figures>{{l.chunks[0].key(), 0, 0, 0, 0, 0}}));
}

TEST_P(StoreContract, AnImportIntoAStoreWithSomeOfItAddsTheFiguresAndKeepsTheLaterUse) {
  const Learned l = dissertationLearned();
  const auto store = open();
  store->storeChunks({l.chunks[0]});
  store->recordUse({l.chunks[0].key()}, 400);
  store->recordOutcomes({{l.chunks[0], 2, 1}});
  store->addEvidence({{"ps1_gps", "5", "r3", 1, 1}});
  const LearnedResult r = store->importLearned({{l.chunks[1], {2, 1, 50, 0, 0}}, {l.chunks[0], {4, 3, 300, 6, 5}}},
                                               {l.templates[0]}, {{"ps1_gps", "5", "r3", 4, 1}, {"s", "t", "r", 0, 0}});
  EXPECT_EQ(r.chunks.added, 1u);
  EXPECT_EQ(r.chunks.present, 1u);
  const std::vector<Figures> want{{l.chunks[0].key(), 5, 4, 400, 8, 6}, {l.chunks[1].key(), 2, 1, 50, 0, 0}};
  EXPECT_EQ(figuresOf(*store), want);
  EXPECT_EQ(evidenceOf(*store), (decltype(evidenceOf(*store)){{"ps1_gps", "5", "r3", 5, 2}}));
  store->importLearned({{l.chunks[1], {1, 0, 900, 0, 0}}}, {}, {});
  EXPECT_EQ(std::get<3>(figuresOf(*store)[1]), 900);
}

TEST_P(StoreContract, AnImportWithABadFigureStoresNothing) {
  const Learned l = dissertationLearned();
  const auto store = open();
  store->storeChunks({l.chunks[0]});
  EXPECT_THROW(store->importLearned({{l.chunks[1], {1, 0, 0, 0, 0}}, {l.chunks[0], {1, 0, 0, 1, 2}}}, l.templates,
                                    {{"s", "t", "r", 1, 1}}),
               std::invalid_argument);
  EXPECT_THROW(store->importLearned({{l.chunks[1], {1, 0, 0, 0, 0}}}, l.templates, {{"s", "t", "r", 1, 2}}),
               std::invalid_argument);
  EXPECT_THROW(store->importLearned({{l.chunks[1], {-1, 0, 0, 0, 0}}}, {}, {}), std::invalid_argument);
  EXPECT_EQ(figuresOf(*store), (std::vector<Figures>{{l.chunks[0].key(), 1, 0, 0, 0, 0}}));
  EXPECT_EQ(store->coalitionCount(), 0u);
  EXPECT_TRUE(store->evidence().empty());
  EXPECT_THROW(open(StoreAccess::ReadOnly)->importLearned({}, {}, {}), std::logic_error);
}

}  // namespace
}  // namespace sbcorla
