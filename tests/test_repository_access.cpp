// Repositories where they cannot be written, and repositories another writer holds (issue
// 36, item 5): a repository on a read-only filesystem, or a read-only file in a read-only
// directory, is listed, exported and read by every search, while the commands that write it
// exit 2 saying it is read-only; one that another writer holds is refused with exit 2 after
// the lock timeout (--lock-timeout, 5 s by default), naming the lock, with nothing written,
// while reads go on. Every repository passes PRAGMA integrity_check afterwards and every
// search runs on it.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/coalition_search.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "sbcorla/util/sqlite.hpp"
#include "sqlite/sqlite_store.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/repository_health.hpp"

namespace sbcorla {
namespace {

namespace fs = std::filesystem;
using test::CliResult;

/// A repository holding the dissertation's 3 chunks and 11 coalition templates.
fs::path harvestedRepository(const fs::path& file) {
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  std::vector<std::string> args = {"chunks",      "harvest",    "--repo",
                                   file.string(), "--solution", (ex / "solution.json").string()};
  const auto problem = test::dissertationProblemArgs();
  args.insert(args.end(), problem.begin(), problem.end());
  const auto r = test::runCli(args);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return file;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Runs the command with `dir` bind-mounted read-only over itself, in a user and mount
/// namespace of its own (`unshare -rm`): the OS refuses every write there, root's too.
CliResult onReadOnlyMount(const fs::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"unshare",
                                   "-rm",
                                   "sh",
                                   "-c",
                                   "mount --bind -o ro \"$0\" \"$0\" && exec \"$@\"",
                                   dir.string(),
                                   test::cliPath().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::runProgram(argv);
}

/// Why read-only bind mounts cannot be made here (empty when they can).
std::string readOnlyMountUnavailable(const fs::path& dir) {
  const std::string probe =
      "mount --bind -o ro \"$0\" \"$0\" || exit 97; touch \"$0/probe\" 2>/dev/null && exit 98; exit 0";
  const auto r = test::runProgram({"unshare", "-rm", "sh", "-c", probe, dir.string()});
  if (r.exitCode == 0) return "";
  if (r.exitCode == 98) return "a read-only bind mount did not refuse a write";
  return "unshare -rm with a read-only bind mount is not available here (exit " + std::to_string(r.exitCode) +
         "): " + r.err;
}

void expectReadOnlyRefusal(const CliResult& r, const std::string& what) {
  EXPECT_EQ(r.exitCode, 2) << what << ": " << r.err;
  EXPECT_TRUE(contains(r.err, "read-only")) << what << ": " << r.err;
}

TEST(RepositoryAccess, ARepositoryOnAReadOnlyFilesystemIsReadAndRefusedForWriting) {
  // "unable to open database file", exit 2, for `chunks list` and ECA: SQLite's WAL mode
  // needs a -shm file beside the database, which a read-only filesystem cannot take.
  const test::TempDir dir;
  const fs::path ro = dir.path() / "ro", out = dir.path() / "out";
  fs::create_directories(ro);
  fs::create_directories(out);
  if (const std::string why = readOnlyMountUnavailable(ro); !why.empty()) GTEST_SKIP() << why;
  const fs::path repo = harvestedRepository(ro / "r.db");
  const std::string before = test::readText(repo);
  const std::string r = repo.string();

  auto res = onReadOnlyMount(ro, {"chunks", "list", "--repo", r});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  EXPECT_TRUE(contains(res.out, "3 chunks")) << res.out;
  res = onReadOnlyMount(ro, {"chunks", "show", "0", "--repo", r});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  const fs::path exported = out / "x.json";
  res = onReadOnlyMount(ro, {"chunks", "export", "--repo", r, "--out", exported.string()});
  ASSERT_EQ(res.exitCode, 0) << res.err;
  const auto exchange = service::parseChunkExchange(test::readText(exported), exported.string());
  EXPECT_EQ(exchange.chunks.size(), 3u);
  EXPECT_EQ(exchange.coalitions.size(), 11u);
  res = onReadOnlyMount(ro, {"chunks", "prune", "--dry-run", "--repo", r});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  for (const std::string& algo : test::chunkSearches()) {
    const fs::path plan = out / (algo + ".json");
    std::vector<std::string> args = {"solve", "--algo", algo, "--repo", r, "--out", plan.string(), "--time-limit", "1"};
    if (algo == "eca3") args = with(args, {"--set", "orderings=64"});
    res = onReadOnlyMount(ro, with(args, test::dissertationProblemArgs()));
    ASSERT_EQ(res.exitCode, 0) << algo << ": " << res.err;
    EXPECT_TRUE(contains(res.out, "5 of 5 robots assigned")) << algo << ": " << res.out;
    if (algo == "eca") {
      const auto stats = nlohmann::json::parse(test::readText(plan))["stats"];
      EXPECT_EQ(stats["chunk_use"]["recorded"], false) << stats.dump();
      EXPECT_TRUE(contains(stats["chunk_use"]["why"].get<std::string>(), "read-only")) << stats.dump();
    }
  }
  // What writes it is refused before any work, naming it.
  expectReadOnlyRefusal(onReadOnlyMount(ro, {"chunks", "import", exported.string(), "--repo", r}), "import");
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  expectReadOnlyRefusal(
      onReadOnlyMount(ro, with({"chunks", "harvest", "--repo", r, "--solution", (ex / "solution.json").string()},
                               test::dissertationProblemArgs())),
      "harvest");
  expectReadOnlyRefusal(onReadOnlyMount(ro, with({"learn", "--repo", r, "-g", "2"}, test::dissertationProblemArgs())),
                        "learn");
  expectReadOnlyRefusal(onReadOnlyMount(ro, {"chunks", "prune", "--repo", r}), "prune");

  EXPECT_EQ(test::readText(repo), before);
  EXPECT_FALSE(fs::exists(repo.string() + "-wal"));
  test::expectHealthy(repo, "after the read-only mount");
}

TEST(RepositoryAccess, ALogNotYetInTheFileOnAReadOnlyFilesystemIsRefusedNamingIt) {
  // A -wal with commits not yet in the file cannot be read without its -shm; reading the
  // file as immutable would miss them, so the read is refused, saying what to do.
  const test::TempDir dir;
  const fs::path ro = dir.path() / "ro";
  fs::create_directories(ro);
  if (const std::string why = readOnlyMountUnavailable(ro); !why.empty()) GTEST_SKIP() << why;
  const fs::path source = harvestedRepository(dir.path() / "r.db");
  {
    const auto writer = openStore(source.string());  // WAL: the next commit stays in the -wal while it is open
    const Problem p = test::dissertation();
    writer->storeChunks(harvestChunks(p, test::dissertationSolution(p)));
    writer->recordUse({harvestChunks(p, test::dissertationSolution(p)).front().key()}, 1);
    ASSERT_GT(fs::file_size(source.string() + "-wal"), 0u);
    fs::copy_file(source, ro / "r.db");
    fs::copy_file(source.string() + "-wal", (ro / "r.db").string() + "-wal");
  }
  const std::string repo = (ro / "r.db").string();
  const auto res = onReadOnlyMount(ro, {"chunks", "list", "--repo", repo});
  EXPECT_EQ(res.exitCode, 2) << res.err;
  EXPECT_TRUE(contains(res.err, repo + "-wal holds changes not yet in the file")) << res.err;
  // Where it can be written, SQLite folds the log in and nothing was lost.
  const auto listed = test::runCli({"chunks", "list", "--repo", repo});
  EXPECT_EQ(listed.exitCode, 0) << listed.err;
  EXPECT_TRUE(contains(listed.out, "used 1")) << listed.out;
  test::expectHealthy(ro / "r.db", "the copy with its log");
}

/// Runs the command as a user the permissions apply to: this one, or (as root, whom chmod
/// does not stop) nobody through setpriv; nullopt, with the reason, when neither is possible.
struct Unprivileged {
  std::string why;  // empty: available
  [[nodiscard]] CliResult run(const std::vector<std::string>& args) const {
    if (::geteuid() != 0) return test::runCli(args);
    std::vector<std::string> argv = {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups",
                                     test::cliPath().string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return test::runProgram(argv);
  }
  static Unprivileged find() {
    if (::geteuid() != 0) return {};
    const auto r = test::runProgram(
        {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", test::cliPath().string(), "--version"});
    if (r.exitCode != 0)
      return {"running as root, where chmod does not refuse, and setpriv cannot run the command as nobody (exit " +
              std::to_string(r.exitCode) + "): " + r.err};
    return {};
  }
};

TEST(RepositoryAccess, AReadOnlyFileInAReadOnlyDirectoryIsReadAndRefusedForWriting) {
  const Unprivileged as = Unprivileged::find();
  if (!as.why.empty()) GTEST_SKIP() << as.why;
  const test::TempDir dir;
  const fs::path ro = dir.path() / "ro", out = dir.path() / "out";
  fs::create_directories(ro);
  fs::create_directories(out);
  fs::permissions(dir.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(out, fs::perms::all);  // nobody writes the plans there
  const fs::path repo = harvestedRepository(ro / "r.db");
  const std::string before = test::readText(repo);
  const std::string r = repo.string();
  const auto readable = fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read;
  fs::permissions(repo, readable);
  fs::permissions(ro, readable | fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec);

  auto res = as.run({"chunks", "list", "--repo", r});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  EXPECT_TRUE(contains(res.out, "3 chunks")) << res.out;
  res = as.run({"chunks", "export", "--repo", r, "--out", (out / "x.json").string()});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  for (const std::string& algo : std::vector<std::string>{"eca", "eca3"}) {
    std::vector<std::string> args = {
        "solve", "--algo", algo, "--repo", r, "--out", (out / (algo + ".json")).string(), "--time-limit", "1"};
    res = as.run(with(args, test::dissertationProblemArgs()));
    EXPECT_EQ(res.exitCode, 0) << algo << ": " << res.err;
  }
  expectReadOnlyRefusal(as.run({"chunks", "import", (out / "x.json").string(), "--repo", r}), "import");
  EXPECT_FALSE(fs::exists(r + "-shm"));  // read as immutable: nothing created beside it

  // A directory its owner can write while this user cannot: a writer may come at any time, so
  // the file is not read as immutable; the refusal says why and what to do.
  if (::geteuid() == 0) {
    fs::permissions(ro, fs::perms::owner_write, fs::perm_options::add);
    fs::permissions(repo, fs::perms::owner_write, fs::perm_options::add);
    res = as.run({"chunks", "list", "--repo", r});
    EXPECT_EQ(res.exitCode, 2) << res.err;
    EXPECT_TRUE(contains(res.err, "others may be writing the file")) << res.err;
  } else {
    std::printf("note: the case of a directory another user can write needs root; not run\n");
  }
  fs::permissions(ro, fs::perms::owner_all);
  fs::permissions(repo, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(test::readText(repo), before);
  test::expectHealthy(repo, "after the read-only directory");
}

TEST(RepositoryAccess, AnImmutableOpenReadsWhatTheSearchesAndAnExportNeed) {
  // The path a read-only location takes, forced through the API (so it is tested where the
  // OS cannot be made to refuse writes).
  const test::TempDir dir;
  const fs::path file = harvestedRepository(dir.path() / "r.db");
  {
    const SqliteDatabase db(file, 1000, SqliteMode::Immutable);
    EXPECT_TRUE(db.immutable());
    EXPECT_TRUE(db.readOnly());
  }
  const auto normal = openStore(file.string(), StoreAccess::ReadOnly);
  const auto sqlite = std::make_shared<SqliteStore>(file, file.string(), StoreAccess::ReadOnly, StoreOptions{}, true);
  EXPECT_TRUE(sqlite->immutable());
  const std::shared_ptr<LearnedStore> immutable = sqlite;
  EXPECT_FALSE(normal->writable() && immutable->writable());
  EXPECT_FALSE(immutable->writable());
  EXPECT_TRUE(immutable->integrityOk());
  EXPECT_EQ(immutable->chunkCount(), 3u);
  EXPECT_EQ(immutable->coalitionCount(), 11u);
  EXPECT_EQ(service::chunkExchangeJson(immutable->queryStored(), immutable->allCoalitions()),
            service::chunkExchangeJson(normal->queryStored(), normal->allCoalitions()));
  const Problem p = test::dissertation();
  const SolveResult eca = ChunkSearchSolver(EcaParams{}, false, immutable).solve(p, Termination{});
  EXPECT_TRUE(eca.figures.complete);
  EXPECT_DOUBLE_EQ(eca.figures.cost, 17.0);
  Eca3Params params;
  params.orderings = 16;
  const SolveResult eca3 = CoalitionSearchSolver(params, immutable).solve(p, Termination{});
  EXPECT_TRUE(validate(p, eca3.solution).valid());
  EXPECT_TRUE(eca3.figures.complete);
  EXPECT_THROW(immutable->storeChunks({}), std::logic_error);
  test::expectHealthy(file, "after the immutable reads");
}

/// Holds the write lock of `file` from a child process until destroyed (rolled back: nothing
/// of it is written). A child, not a connection of this process: POSIX locks are the
/// process's, and any close of the file here (reading its bytes) would drop them.
class ChildWriteLock {
 public:
  explicit ChildWriteLock(const fs::path& file) {
    int ready[2], done[2];
    if (::pipe(ready) != 0 || ::pipe(done) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      ::close(done[1]);
      int rc = 0;
      try {
        SqliteDatabase db(file);
        db.exec("BEGIN IMMEDIATE");
        const char yes = 'y';
        if (::write(ready[1], &yes, 1) != 1) rc = 1;
        char any = 0;
        while (::read(done[0], &any, 1) > 0) {
        }
        db.exec("ROLLBACK");
      } catch (...) {
        rc = 1;
      }
      ::_exit(rc);
    }
    ::close(ready[1]);
    ::close(done[0]);
    done_ = done[1];
    char got = 0;
    held_ = ::read(ready[0], &got, 1) == 1;
    ::close(ready[0]);
  }
  ~ChildWriteLock() {
    ::close(done_);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  ChildWriteLock(const ChildWriteLock&) = delete;
  ChildWriteLock& operator=(const ChildWriteLock&) = delete;
  [[nodiscard]] bool held() const { return held_; }

 private:
  pid_t pid_ = -1;
  int done_ = -1;
  bool held_ = false;
};

/// Holds the write lock of `file` from another connection of this process until destroyed
/// (rolled back: nothing of it is written).
class WriteLock {
 public:
  explicit WriteLock(const fs::path& file) : db_(file) { db_.exec("BEGIN IMMEDIATE"); }
  ~WriteLock() {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {  // destructor: the connection closes anyway
    }
  }
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;

 private:
  SqliteDatabase db_;
};

double secondsOf(const std::function<void()>& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(RepositoryAccess, ALockedRepositoryIsRefusedAfterTheLockTimeoutAndReadsGoOn) {
  // `chunks import` was still waiting after 20 s (a 30 s busy timeout) where the README
  // promises exit 2 for a locked repository to be written.
  const test::TempDir dir;
  const fs::path repo = harvestedRepository(dir.path() / "r.db");
  const std::string r = repo.string();
  const fs::path exported = dir.path() / "x.json";
  ASSERT_EQ(test::runCli({"chunks", "export", "--repo", r, "--out", exported.string()}).exitCode, 0);
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const auto expectLocked = [&](const CliResult& res, const std::string& wait, const std::string& what) {
    EXPECT_EQ(res.exitCode, 2) << what << ": " << res.err;
    EXPECT_TRUE(contains(res.err, "error: " + r +
                                      ": --repo: the repository is locked by another writer (gave up "
                                      "after waiting " +
                                      wait + " s"))
        << what << ": " << res.err;
  };
  const std::string before = test::readText(repo);
  {
    const ChildWriteLock lock(repo);
    ASSERT_TRUE(lock.held());
    CliResult res;
    double s = secondsOf([&] {
      res = test::runCli({"chunks", "import", exported.string(), "--repo", r, "--lock-timeout", "0.5"});
    });
    expectLocked(res, "0.5", "import");
    std::printf("locked chunks import with --lock-timeout 0.5 ended after %.2f s\n", s);
    s = secondsOf([&] {
      res = test::runCli(with(
          {"chunks", "harvest", "--repo", r, "--lock-timeout", "0.5", "--solution", (ex / "solution.json").string()},
          test::dissertationProblemArgs()));
    });
    expectLocked(res, "0.5", "harvest");
    std::printf("locked chunks harvest ended after %.2f s\n", s);
    s = secondsOf([&] {
      res = test::runCli(
          with({"learn", "--repo", r, "--lock-timeout", "0.5", "-g", "2"}, test::dissertationProblemArgs()));
    });
    EXPECT_EQ(res.exitCode, 2) << res.err;
    EXPECT_TRUE(
        contains(res.err, r + ": --repo: the repository is locked by another writer (gave up after waiting 0.5 s"))
        << res.err;
    EXPECT_FALSE(contains(res.out, "el:")) << res.out;  // refused before the teacher ran
    std::printf("locked learn ended after %.2f s\n", s);
    expectLocked(test::runCli({"chunks", "prune", "--repo", r, "--lock-timeout", "0"}), "0", "prune");
    expectLocked(test::runCliWithInput(with({"online", "--repo", r, "--lock-timeout", "0.2", "--improve-seconds", "0"},
                                            test::dissertationProblemArgs()),
                                       ""),
                 "0.2", "online");
    // The default wait.
    s = secondsOf([&] { res = test::runCli({"chunks", "import", exported.string(), "--repo", r}); });
    expectLocked(res, "5", "import with the default wait");
    std::printf("locked chunks import with the default lock timeout ended after %.2f s\n", s);

    // Reads do not wait for the writer (WAL).
    s = secondsOf([&] { res = test::runCli({"chunks", "list", "--repo", r, "--lock-timeout", "0"}); });
    EXPECT_EQ(res.exitCode, 0) << res.err;
    EXPECT_TRUE(contains(res.out, "3 chunks")) << res.out;
    std::printf("chunks list on the locked repository took %.2f s\n", s);
    for (const std::string& algo : test::chunkSearches()) {
      const fs::path plan = dir.path() / (algo + ".json");
      res = test::solveWith(algo, repo, plan, {"--lock-timeout", "0.2"});
      ASSERT_EQ(res.exitCode, 0) << algo << ": " << res.err;
      EXPECT_TRUE(contains(res.out, "5 of 5 robots assigned")) << algo << ": " << res.out;
      const auto stats = nlohmann::json::parse(test::readText(plan))["stats"];
      if (stats.contains("chunk_use")) {  // counting uses is a write: it gives up
        EXPECT_EQ(stats["chunk_use"]["recorded"], false) << algo << ": " << stats.dump();
        EXPECT_TRUE(contains(stats["chunk_use"].value("why", ""), "locked by another writer")) << stats.dump();
      }
    }
    EXPECT_EQ(test::readText(repo), before);
  }
  // Nothing of the refused commands was written; once the lock is gone they run.
  const auto store = openStore(r, StoreAccess::ReadOnly);
  EXPECT_EQ(store->chunkCount(), 3u);
  EXPECT_EQ(store->coalitionCount(), 11u);
  for (const StoredChunk& c : store->queryStored()) EXPECT_EQ(c.usage.harvested, 1) << c.chunk.key();
  test::expectHealthy(repo, "after the lock");
  const auto res = test::runCli({"chunks", "import", exported.string(), "--repo", r, "--lock-timeout", "0.5"});
  EXPECT_EQ(res.exitCode, 0) << res.err;
  EXPECT_TRUE(contains(res.out, "imported 3 chunks: 0 new, 3 already present")) << res.out;
  EXPECT_EQ(test::integrityOf(repo), "ok");
}

TEST(RepositoryAccess, ATransactionInsideAnotherIsASavepointOfIt) {
  const test::TempDir dir;
  SqliteDatabase db(dir.path() / "t.db");
  db.exec("CREATE TABLE t (x INTEGER)");
  const auto rows = [&] {
    SqliteStatement q(db.handle(), "SELECT COUNT(*) FROM t");
    q.step();
    return q.integer(0);
  };
  {
    SqliteTransaction outer(db);
    db.exec("INSERT INTO t VALUES (1)");
    {
      SqliteTransaction inner(db);
      db.exec("INSERT INTO t VALUES (2)");
    }  // rolled back alone
    EXPECT_EQ(rows(), 1);
    {
      SqliteTransaction inner(db);
      db.exec("INSERT INTO t VALUES (3)");
      inner.commit();
    }
    EXPECT_EQ(rows(), 2);
  }  // the outer one rolled back: both gone
  EXPECT_EQ(rows(), 0);
  {
    SqliteTransaction outer(db);
    {
      SqliteTransaction inner(db);
      db.exec("INSERT INTO t VALUES (4)");
      inner.commit();
    }
    outer.commit();
  }
  EXPECT_EQ(rows(), 1);
}

TEST(RepositoryAccess, StoreLockedNamesTheStoreAndItsWaitAndReadersAreNotBlocked) {
  const test::TempDir dir;
  const fs::path file = harvestedRepository(dir.path() / "r.db");
  const std::string location = file.string();
  const Problem p = test::dissertation();
  const auto chunks = harvestChunks(p, test::dissertationSolution(p));
  const auto writer = openStore(location, StoreAccess::ReadWrite, StoreOptions{0.1});
  {
    const WriteLock lock(file);
    try {
      (void)openStore(location, StoreAccess::ReadWrite, StoreOptions{0.1});
      ADD_FAILURE() << "a ReadWrite open of a locked store succeeded";
    } catch (const StoreLocked& e) {
      EXPECT_EQ(e.location(), location);
      EXPECT_DOUBLE_EQ(e.waitedSeconds(), 0.1);
      EXPECT_TRUE(contains(e.what(), location + ": the repository is locked by another writer")) << e.what();
    }
    EXPECT_THROW(writer->storeChunks(chunks), StoreLocked);  // opened before: its writes wait too
    EXPECT_THROW(writer->recordUse({chunks.front().key()}, 1), StoreLocked);
    const auto reader = openStore(location, StoreAccess::ReadOnly, StoreOptions{0});
    EXPECT_EQ(reader->queryStored().size(), 3u);
    EXPECT_EQ(reader->relevantTo(p).size(), 3u);
    CoalitionFilter all;
    all.required = {"f1"};
    all.playable = [](std::string_view) { return true; };
    EXPECT_FALSE(reader->serving(all).templates.empty());
    EXPECT_EQ(writer->chunkCount(), 3u);  // a read on the writer's connection does not wait either
  }
  EXPECT_EQ(writer->storeChunks(chunks).present, 3u);  // the lock gone, the same store writes
  // A harvest's two levels are one transaction: refused whole while another writer holds it.
  const auto templates = harvestCoalitions(p, test::dissertationSolution(p));
  const test::TempDir other;
  const auto fresh = openStore((other.path() / "new.db").string(), StoreAccess::ReadWrite, StoreOptions{0.1});
  {
    const WriteLock lock(other.path() / "new.db");
    EXPECT_THROW(fresh->storeLearned(chunks, {}, templates), StoreLocked);
  }
  EXPECT_EQ(fresh->chunkCount(), 0u);
  EXPECT_EQ(fresh->coalitionCount(), 0u);
  const LearnedResult stored = fresh->storeLearned(chunks, {{chunks.front(), 2, 1}}, templates);
  EXPECT_EQ(stored.chunks.added, 3u);
  EXPECT_EQ(stored.coalitions.added, 11u);
  EXPECT_EQ(fresh->records().at(chunks.front().key()).trials, 2);
  EXPECT_THROW(openStore(location, StoreAccess::ReadOnly)->storeLearned(chunks, {}, {}), std::logic_error);
  EXPECT_THROW((void)openStore(location, StoreAccess::ReadOnly, StoreOptions{-1}), std::invalid_argument);
  EXPECT_THROW((void)openStore(location, StoreAccess::ReadOnly, StoreOptions{std::nan("")}), std::invalid_argument);
  test::expectHealthy(file, "after the API's lock");
}

}  // namespace
}  // namespace sbcorla
