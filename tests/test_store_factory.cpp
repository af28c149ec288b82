// The factory of learned stores (chunks/store_factory.hpp): how a location picks its
// backend, what it refuses, how a backend registers, and passwords kept out of messages.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "sbcorla/chunks/chunk_use.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(StoreFactory, SqliteIsAlwaysRegisteredFirst) {
  const auto schemes = storeBackends();
  ASSERT_FALSE(schemes.empty());
  EXPECT_EQ(schemes.front(), "sqlite");
}

TEST(StoreFactory, APathAndTheSqliteSchemesNameOneFile) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const Problem p = test::dissertation();
  openStore(file.string())->storeChunks(harvestChunks(p, test::dissertationSolution(p)));
  for (const std::string& location : {file.string(), "sqlite:" + file.string(), "SQLite://" + file.string()}) {
    EXPECT_EQ(storeScheme(location), "sqlite") << location;
    EXPECT_TRUE(storeExists(location)) << location;
    ASSERT_TRUE(storeFile(location).has_value());
    EXPECT_EQ(*storeFile(location), file) << location;
    EXPECT_EQ(openStore(location, StoreAccess::ReadOnly)->chunkCount(), 3u) << location;
  }
  EXPECT_FALSE(storeExists((dir.path() / "missing.db").string()));
  EXPECT_FALSE(storeExists("sqlite:" + (dir.path() / "missing.db").string()));
}

TEST(StoreFactory, AnUnknownSchemeWithSlashesIsRefusedAndAnyOtherTextIsAPath) {
  const std::string why = messageOf([] { (void)openStore("mongodb://user:secret@db.example/sbcorla"); });
  EXPECT_NE(why.find("no store backend for scheme 'mongodb'"), std::string::npos) << why;
  EXPECT_NE(why.find("known: sqlite"), std::string::npos) << why;
  EXPECT_EQ(why.find("secret"), std::string::npos) << "a password in a message: " << why;
  EXPECT_THROW((void)storeExists("nosuch://x"), std::invalid_argument);
  EXPECT_THROW((void)openStore(""), std::invalid_argument);
  EXPECT_THROW((void)openStore("sqlite:"), std::invalid_argument);
  EXPECT_THROW((void)openStore("sqlite://relative.db"), std::invalid_argument);  // sqlite:// wants an absolute path
  // Not a registered scheme and no "//": a file name with a colon.
  EXPECT_EQ(storeScheme("my:file.db"), "sqlite");
  ASSERT_TRUE(storeFile("my:file.db").has_value());
  EXPECT_EQ(*storeFile("my:file.db"), std::filesystem::path("my:file.db"));
}

TEST(StoreFactory, ARegisteredBackendGetsItsLocationsWhole) {
  test::TempDir dir;
  static std::vector<std::string> seen;  // the opener outlives the test: the registry keeps it
  static const std::filesystem::path file = dir.path() / "behind.db";
  static bool registered = false;
  if (!registered) {  // once per process (--gtest_repeat)
    registerStoreBackend("contract-test", [](const std::string& location, StoreAccess access) {
      seen.push_back(location);
      return openStore(file.string(), access);
    });
    registered = true;
  }
  seen.clear();
  EXPECT_EQ(storeScheme("Contract-Test://anything/at/all"), "contract-test");
  openStore("contract-test://anything/at/all")->storeChunks({});
  EXPECT_EQ(seen, std::vector<std::string>{"contract-test://anything/at/all"});
  EXPECT_TRUE(storeExists("contract-test:x"));  // no exists(): opening read-only decides
  EXPECT_FALSE(storeFile("contract-test:x").has_value());
  const auto schemes = storeBackends();
  EXPECT_NE(std::find(schemes.begin(), schemes.end(), "contract-test"), schemes.end());
  EXPECT_THROW(registerStoreBackend("contract-test", [](const std::string&, StoreAccess) { return nullptr; }),
               std::invalid_argument);
  EXPECT_THROW(registerStoreBackend("9lives", [](const std::string&, StoreAccess) { return nullptr; }),
               std::invalid_argument);
  StoreBackend empty;
  empty.scheme = "empty";
  EXPECT_THROW(registerStoreBackend(empty), std::invalid_argument);
}

TEST(StoreFactory, PostgresqlLocationsAreTheirBackendsOrRefusedSayingWhy) {
  const auto schemes = storeBackends();
  EXPECT_EQ(std::count(schemes.begin(), schemes.end(), "postgres"), 0) << "an alias is not listed";
#ifdef SBCORLA_WITH_POSTGRESQL
  EXPECT_EQ(std::count(schemes.begin(), schemes.end(), "postgresql"), 1);
  EXPECT_EQ(storeScheme("postgres://h/db"), "postgresql");
  EXPECT_EQ(storeScheme("PostgreSQL://h/db"), "postgresql");
  EXPECT_FALSE(storeFile("postgresql://h/db").has_value());  // no file for the commands' file checks
  EXPECT_THROW((void)openStore("postgresql:dbname=x"), std::invalid_argument);
  EXPECT_THROW((void)openStore("postgresql://h/db?schema=a;b"), std::invalid_argument);
#else
  const std::string why = messageOf([] { (void)openStore("postgresql://user:secret@h/db"); });
  EXPECT_NE(why.find("built without PostgreSQL support"), std::string::npos) << why;
  EXPECT_EQ(why.find("secret"), std::string::npos) << why;
#endif
}

TEST(StoreFactory, RedactedLocationHidesPasswordsOnly) {
  EXPECT_EQ(redactedLocation("scs.db"), "scs.db");
  EXPECT_EQ(redactedLocation("sqlite:///tmp/x.db"), "sqlite:///tmp/x.db");
  EXPECT_EQ(redactedLocation("postgresql://alice:s3cret@host:5432/db"), "postgresql://alice:***@host:5432/db");
  EXPECT_EQ(redactedLocation("postgresql://alice@host/db"), "postgresql://alice@host/db");
  EXPECT_EQ(redactedLocation("postgresql://host/db?user=a&password=s3cret&sslmode=require"),
            "postgresql://host/db?user=a&password=***&sslmode=require");
  EXPECT_EQ(redactedLocation("pg:host=h password=s3cret dbname=d"), "pg:host=h password=*** dbname=d");
}

TEST(StoreFactory, ChunkUseIsCountedOnlyWhereTheStoreCanBeWritten) {
  test::TempDir dir;
  const auto file = (dir.path() / "scs.db").string();
  const Problem p = test::dissertation();
  const TeamSolution s = test::dissertationSolution(p);
  openStore(file)->storeChunks(harvestChunks(p, s));
  const auto counted = recordChunkUse(file, p, s);
  EXPECT_EQ(counted["recorded"], 3);
  EXPECT_EQ(counted["plan_chunks"], 3);
  EXPECT_EQ(openStore(file, StoreAccess::ReadOnly)->queryStored().front().usage.used, 1);
  std::filesystem::permissions(file, std::filesystem::perms::owner_read, std::filesystem::perm_options::replace);
  if (::geteuid() != 0) {  // root writes whatever the permissions say
    const auto refused = recordChunkUse(file, p, s);
    EXPECT_EQ(refused["recorded"], false);
    EXPECT_EQ(refused["why"], file + ": the repository is read-only; uses not counted");
  }
  std::filesystem::permissions(file, std::filesystem::perms::owner_all, std::filesystem::perm_options::replace);
  EXPECT_EQ(recordChunkUse(file, p, TeamSolution{})["recorded"], 0);
}

}  // namespace
}  // namespace sbcorla
