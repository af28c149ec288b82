// Many processes on one PostgreSQL repository (issue 34): concurrent learners writing
// overlapping chunks, a learner killed in the middle of a transaction, the server restarted
// under a running learner. The learners are tests/pg_learner.cpp; the server is the tests'
// own (support/pg_scratch.hpp), or for the restart, one of this test's own.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "sbcorla/chunks/store_factory.hpp"
#include "support/child_process.hpp"
#include "support/learner_chunks.hpp"
#include "support/pg_scratch.hpp"

namespace sbcorla {
namespace {

const std::string kLearner = SBCORLA_PG_LEARNER;

/// A fresh repository (a schema of its own) on the tests' server, dropped afterwards.
class PgLearners : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    const auto server = test::pgTestServer(&why);
    if (!server) GTEST_SKIP() << "no PostgreSQL server for the tests: " << why;
    base_ = *server;
    schema_ = test::uniquePgSchema("learners");
    location_ = test::pgSchemaLocation(base_, schema_);
  }
  void TearDown() override {
    if (!schema_.empty()) test::pgExec(base_, "DROP SCHEMA IF EXISTS " + schema_ + " CASCADE");
  }
  std::string base_, schema_, location_;
};

/// The batches whose every chunk is stored, and whether any batch is stored in part.
struct BatchesFound {
  std::set<int> whole;
  std::set<int> partial;
};

BatchesFound batchesIn(const LearnedStore& store, int size) {
  std::map<int, int> counts;
  for (const FirstLevelChunk& c : store.query()) {
    const std::string& tag = c.robotTypes.front();  // "tb<batch>_<j>"
    ++counts[std::stoi(tag.substr(2, tag.find('_') - 2))];
  }
  BatchesFound found;
  for (const auto& [batch, n] : counts) (n == size ? found.whole : found.partial).insert(batch);
  return found;
}

int committedBatch(const std::string& line) { return std::stoi(line.substr(std::string("committed ").size())); }

TEST_F(PgLearners, EightLearnersStoreTheUnionOfOverlappingChunksExactlyOnce) {
  constexpr int kLearners = 8, kBatches = 6, kSize = 50, kUniverse = 180;
  openStore(location_);                          // created once here; the learners race on the rows, not the tables
  std::map<std::string, std::int64_t> expected;  // key: harvests
  for (int l = 0; l < kLearners; ++l)
    for (int b = 0; b < kBatches; ++b)
      for (const FirstLevelChunk& c : test::overlappingBatch(l, b, kSize, kUniverse)) ++expected[c.key()];
  std::vector<std::unique_ptr<test::ChildProcess>> learners;
  for (int l = 0; l < kLearners; ++l)
    learners.push_back(std::make_unique<test::ChildProcess>(
        std::vector<std::string>{kLearner, location_, "overlap", std::to_string(l), std::to_string(kBatches),
                                 std::to_string(kSize), std::to_string(kUniverse)}));
  for (auto& learner : learners) {
    const auto lines = learner->rest();
    EXPECT_EQ(learner->wait(), 0) << (lines.empty() ? "" : lines.back());
    EXPECT_EQ(lines.size(), static_cast<std::size_t>(kBatches));
  }
  const auto store = openStore(location_, StoreAccess::ReadOnly);
  std::map<std::string, std::int64_t> stored;
  for (const StoredChunk& s : store->queryStored()) {
    EXPECT_TRUE(stored.emplace(s.chunk.key(), s.usage.harvested).second) << "stored twice: " << s.chunk.key();
  }
  EXPECT_EQ(store->chunkCount(), expected.size());
  EXPECT_EQ(stored, expected);  // the union, each harvest counted once
  EXPECT_TRUE(store->integrityOk());
}

TEST_F(PgLearners, ALearnerKilledMidTransactionLosesNothingCommittedAndLeavesNoHalfBatch) {
  constexpr int kSize = 300;
  openStore(location_);
  test::ChildProcess learner({kLearner, location_, "own", "0", "0", std::to_string(kSize)});
  std::set<int> reported;
  while (reported.size() < 3) {
    const auto line = learner.line();
    ASSERT_TRUE(line.has_value()) << "the learner stopped";
    ASSERT_EQ(line->rfind("committed ", 0), 0u) << *line;
    reported.insert(committedBatch(*line));
  }
  // In the middle of a transaction: its session holds a transaction id (it has written)
  // that has not committed yet.
  for (int i = 0; i < 2000; ++i) {
    const std::string busy = test::pgQuery(
        base_,
        "SELECT COUNT(*) FROM pg_stat_activity WHERE backend_xid IS NOT NULL AND pid <> pg_backend_pid() AND "
        "query LIKE '%chunk%'");
    if (busy != "0") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  learner.kill(SIGKILL);
  for (const std::string& line : learner.rest())  // lines it printed before it died
    if (line.rfind("committed ", 0) == 0) reported.insert(committedBatch(line));
  EXPECT_EQ(learner.wait(), 128 + SIGKILL);
  const auto store = openStore(location_, StoreAccess::ReadOnly);
  const BatchesFound found = batchesIn(*store, kSize);
  EXPECT_TRUE(found.partial.empty()) << "a batch stored in part: " << *found.partial.begin();
  for (const int b : reported) EXPECT_TRUE(found.whole.contains(b)) << "reported committed, lost: batch " << b;
  // At most the batch it committed and could not report yet is there besides.
  EXPECT_LE(found.whole.size(), reported.size() + 1);
  EXPECT_TRUE(store->integrityOk());
}

TEST(PgServerRestart, ALearnerRetriesThroughARestartOrReportsItAndLeavesNoHalfBatch) {
  test::PgServerProcess server;  // of its own: the other tests' server keeps running
  if (!server.location()) GTEST_SKIP() << "no PostgreSQL server: " << server.why();
  const std::string location = test::pgSchemaLocation(*server.location(), "restart");
  constexpr int kBatches = 40, kSize = 100;
  openStore(location);
  test::ChildProcess learner({kLearner, location, "own", "0", std::to_string(kBatches), std::to_string(kSize)});
  std::set<int> reported;
  std::string error;
  for (int i = 0; i < 2; ++i) {
    const auto line = learner.line();
    ASSERT_TRUE(line.has_value());
    reported.insert(committedBatch(*line));
  }
  ASSERT_TRUE(server.restart());
  for (const std::string& line : learner.rest()) {
    if (line.rfind("committed ", 0) == 0)
      reported.insert(committedBatch(line));
    else
      error = line;
  }
  const int exit = learner.wait();
  const auto store = openStore(location, StoreAccess::ReadOnly);
  const BatchesFound found = batchesIn(*store, kSize);
  EXPECT_TRUE(found.partial.empty()) << "a batch stored in part: " << *found.partial.begin();
  for (const int b : reported) EXPECT_TRUE(found.whole.contains(b)) << "reported committed, lost: batch " << b;
  // A restart takes about a second, the retries about ten: the learner goes through it.
  EXPECT_EQ(exit, 0) << error;
  if (exit == 0) {
    EXPECT_EQ(reported.size(), static_cast<std::size_t>(kBatches));
    EXPECT_EQ(found.whole.size(), static_cast<std::size_t>(kBatches));
  } else {
    EXPECT_NE(error.find("PostgreSQL"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace sbcorla
