// The PostgreSQL backend beyond the store's contract (test_store_contract.cpp runs that):
// its errors (the password hidden), schema versions, openers racing on a new repository,
// the lock timeout, several repositories in one database, threads sharing one store.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <pqxx/pqxx>
#include <thread>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "support/fixtures.hpp"
#include "support/pg_scratch.hpp"

namespace sbcorla {
namespace {

std::vector<FirstLevelChunk> dissertationChunks() {
  const Problem p = test::dissertation();
  return harvestChunks(p, test::dissertationSolution(p));
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

class PgStore : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    const auto server = test::pgTestServer(&why);
    if (!server) GTEST_SKIP() << "no PostgreSQL server for the tests: " << why;
    base_ = *server;
  }
  void TearDown() override {
    for (const std::string& s : schemas_) test::pgExec(base_, "DROP SCHEMA IF EXISTS " + s + " CASCADE");
  }
  /// A location of a fresh schema, dropped after the test.
  std::string fresh() {
    schemas_.push_back(test::uniquePgSchema("pgstore"));
    return test::pgSchemaLocation(base_, schemas_.back());
  }
  /// The server's location with another user (and password) instead of `sbcorla`.
  [[nodiscard]] std::string as(const std::string& userInfo) const {
    std::string out = base_;
    out.replace(out.find("sbcorla@"), 8, userInfo + "@");
    return out;
  }
  std::string base_;
  std::vector<std::string> schemas_;
};

TEST_F(PgStore, ErrorsNameTheLocationAndPostgresqlsReasonButNeverThePassword) {
  // The server asks `sbcorla_pw` for its password (support/pg_server.sh).
  test::pgExec(base_,
               "DO $$BEGIN CREATE ROLE sbcorla_pw LOGIN PASSWORD 'Right-pw-42'; EXCEPTION WHEN duplicate_object OR "
               "unique_violation THEN NULL; END$$");
  test::pgExec(base_, "GRANT CREATE ON DATABASE postgres TO sbcorla_pw");
  schemas_.push_back(test::uniquePgSchema("pw"));
  const std::string right = test::pgSchemaLocation(as("sbcorla_pw:Right-pw-42"), schemas_.back());
  const auto store = openStore(right);
  EXPECT_EQ(store->storeChunks(dissertationChunks()).added, 3u);
  EXPECT_EQ(store->location().find("Right-pw-42"), std::string::npos) << store->location();
  EXPECT_NE(store->location().find("sbcorla_pw:***@"), std::string::npos) << store->location();

  for (const std::string& wrong :
       {as("sbcorla_pw:Wrong-pw-77"), as("sbcorla_pw") + "?password=Wrong-pw-77", as("sbcorla_pw:Wrong%2Dpw-77")}) {
    const std::string why = messageOf([&] { (void)openStore(wrong); });
    EXPECT_NE(why.find("password authentication failed"), std::string::npos) << why;
    EXPECT_NE(why.find("***"), std::string::npos) << why;
    EXPECT_EQ(why.find("Wrong-pw-77"), std::string::npos) << why;
    EXPECT_EQ(why.find("Wrong%2Dpw-77"), std::string::npos) << why;
    EXPECT_THROW((void)openStore(wrong), std::runtime_error);
  }
  const std::string refused = messageOf([] { (void)openStore("postgresql://u:Secret-1@127.0.0.1:1/postgres"); });
  EXPECT_NE(refused.find("postgresql://u:***@127.0.0.1:1/postgres: cannot connect"), std::string::npos) << refused;
  EXPECT_EQ(refused.find("Secret-1"), std::string::npos) << refused;
  std::string noDatabase = base_;
  noDatabase.replace(noDatabase.rfind("/postgres"), 9, "/no_such_db");
  const std::string missing = messageOf([&] { (void)openStore(noDatabase); });
  EXPECT_NE(missing.find("\"no_such_db\" does not exist"), std::string::npos) << missing;
}

TEST_F(PgStore, ARepositoryOfANewerSbcorlaIsRefused) {
  const std::string location = fresh();
  openStore(location)->storeChunks(dissertationChunks());
  test::pgExec(base_, "UPDATE " + schemas_.back() + ".meta SET value = '99' WHERE key = 'schema_version'");
  for (const StoreAccess access : {StoreAccess::ReadWrite, StoreAccess::ReadOnly}) {
    const std::string why = messageOf([&] { (void)openStore(location, access); });
    EXPECT_NE(why.find("schema version 99 is newer"), std::string::npos) << why;
  }
}

TEST_F(PgStore, ReadOnlyCreatesNoSchemaAndRepositoriesInOneDatabaseAreApart) {
  const std::string a = fresh(), b = fresh();
  EXPECT_FALSE(storeExists(a));
  EXPECT_THROW((void)openStore(a, StoreAccess::ReadOnly), std::runtime_error);
  EXPECT_EQ(test::pgQuery(base_, "SELECT COUNT(*) FROM pg_namespace WHERE nspname = '" + schemas_[0] + "'"), "0");
  openStore(a)->storeChunks(dissertationChunks());
  openStore(b);
  EXPECT_TRUE(storeExists(a));
  EXPECT_EQ(openStore(a, StoreAccess::ReadOnly)->chunkCount(), 3u);
  EXPECT_EQ(openStore(b, StoreAccess::ReadOnly)->chunkCount(), 0u);
}

TEST_F(PgStore, OpenersRacingOnANewRepositoryCreateItOnceAndCountEveryHarvest) {
  const std::string location = fresh();
  const auto chunks = dissertationChunks();
  std::atomic<int> failures{0};
  {
    std::vector<std::jthread> openers;
    for (int i = 0; i < 8; ++i)
      openers.emplace_back([&] {
        try {
          openStore(location)->storeChunks(chunks);
        } catch (const std::exception& e) {
          ++failures;
          ADD_FAILURE() << e.what();
        }
      });
  }
  EXPECT_EQ(failures.load(), 0);
  const auto stored = openStore(location, StoreAccess::ReadOnly)->queryStored();
  ASSERT_EQ(stored.size(), 3u);
  for (const StoredChunk& s : stored) EXPECT_EQ(s.usage.harvested, 8);
}

TEST_F(PgStore, ThreadsSharingOneStoreCountEveryHarvest) {
  const auto store = openStore(fresh());
  const auto chunks = dissertationChunks();
  {
    std::vector<std::jthread> writers;
    for (int i = 0; i < 4; ++i)
      writers.emplace_back([&] {
        for (int j = 0; j < 10; ++j) store->storeChunks(chunks);
      });
  }
  for (const StoredChunk& s : store->queryStored()) EXPECT_EQ(s.usage.harvested, 40);
}

TEST_F(PgStore, AWriterWaitsForALockUpToTheTimeoutThenIsStoreLockedHavingDoneNothing) {
  const std::string location = fresh();
  StoreOptions options;
  options.lockTimeoutSeconds = 0.3;
  const auto store = openStore(location, StoreAccess::ReadWrite, options);
  store->storeChunks({dissertationChunks()[0]});
  pqxx::connection other(base_);
  pqxx::work holder(other);
  holder.exec("LOCK TABLE " + schemas_.back() + ".chunks IN EXCLUSIVE MODE");  // as a prune does
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(store->storeChunks(dissertationChunks()), StoreLocked);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(waited, 0.25);
  EXPECT_LT(waited, 5.0);
  EXPECT_EQ(store->chunkCount(), 1u);  // a read does not wait for the writer
  holder.abort();
  EXPECT_EQ(store->storeChunks(dissertationChunks()).added, 2u);
}

}  // namespace
}  // namespace sbcorla
