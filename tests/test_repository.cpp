// The SCS repository: chunks stored once, queried by output and robot type, JSON round
// trips, several processes writing at once, and a writer killed mid-way.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/chunk_text.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

std::vector<FirstLevelChunk> exampleChunks() {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  const Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  return harvestChunks(p, resolveSolution(p, readSolutionFile(dir / "solution.json")).solution);
}

/// A distinct synthetic chunk per (writer, index).
FirstLevelChunk synthetic(int writer, int i) {
  FirstLevelChunk c;
  c.outputType = i % 2 ? "f1" : "f4";
  c.robotTypes = {"t" + std::to_string(writer)};
  c.nodes = {{"ps1_gps", Role::None, 0, kChunkNoRole}};
  c.edges = {{0, kChunkOutput, c.outputType}};
  c.cost = i;
  c.fingerprint = "w" + std::to_string(writer) + "-" + std::to_string(i);
  return c;
}

TEST(ChunkJson, RoundTripsEveryField) {
  for (const auto& c : exampleChunks()) {
    const auto back = chunkFromJson(nlohmann::json::parse(chunkToJson(c).dump()));
    EXPECT_EQ(back.key(), c.key());
    EXPECT_DOUBLE_EQ(back.cost, c.cost);
  }
  EXPECT_THROW(chunkFromJson(nlohmann::json::parse(R"({"output": "f1"})")), std::invalid_argument);
  auto j = chunkToJson(exampleChunks()[1]);
  j["nodes"][0]["about"] = 7;  // no such role
  EXPECT_THROW(chunkFromJson(j), std::invalid_argument);
}

void expectSameChunks(const std::vector<FirstLevelChunk>& a, const std::vector<FirstLevelChunk>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key(), b[i].key());  // output, robot types, nodes, edges, fingerprint
    EXPECT_DOUBLE_EQ(a[i].cost, b[i].cost);
    EXPECT_EQ(a[i].edges.size(), b[i].edges.size());
  }
}

TEST(ChunkText, RoundTripsEveryFieldInFigure42sFormat) {
  const auto chunks = exampleChunks();
  const std::string text = chunksToText(chunks);
  // Figure 4.3's chunk, in our roles: type 6 receives its position from a type-4 helper.
  EXPECT_NE(text.find("robot 3 6 self 4 helper1 5 helper2"), std::string::npos) << text;
  EXPECT_NE(text.find("n0 cs_other receive 6 self 0 -> out:f1"), std::string::npos) << text;
  expectSameChunks(chunksFromText(text, "chunks.txt"), chunks);
  EXPECT_EQ(chunksToText(chunksFromText(text, "chunks.txt")), text);
  EXPECT_TRUE(chunksFromText("# nothing\n\n", "empty.txt").empty());
}

TEST(ChunkText, MalformedInputNamesTheLine) {
  const std::string good = chunksToText({exampleChunks()[0]});
  const auto lineOf = [](const std::string& text) {
    try {
      chunksFromText(text, "bad.txt");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.txt");
      return e.line();
    }
    return -1;
  };
  EXPECT_EQ(lineOf("robot 1 5 self\n"), 1);  // no header
  std::string noEnd = good.substr(0, good.rfind("$$"));
  EXPECT_EQ(lineOf(noEnd), static_cast<int>(std::count(noEnd.begin(), noEnd.end(), '\n')));  // not closed
  std::string badRole = good;
  badRole.replace(badRole.find("self 0"), 6, "boss 0");
  EXPECT_EQ(lineOf(badRole), 3);
  std::string badTarget = good;
  badTarget.replace(badTarget.find("out:"), 4, "n9:");
  EXPECT_EQ(lineOf(badTarget), 3);
  std::string badCount = good;
  badCount.replace(badCount.find(" 1 1 f1"), 7, " 7 1 f1");
  EXPECT_GT(lineOf(badCount), 0);
}

TEST(Repository, StoresEachChunkOnceAndQueriesByTypes) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  const auto chunks = exampleChunks();
  {
    const auto repo = openStore(file);
    const auto first = repo->storeChunks(chunks);
    EXPECT_EQ(first.added, 3u);
    EXPECT_EQ(first.present, 0u);
    const auto again = repo->storeChunks(chunks);
    EXPECT_EQ(again.added, 0u);
    EXPECT_EQ(again.present, 3u);
  }
  const auto repo = openStore(file);  // reopened: everything persisted
  EXPECT_EQ(repo->chunkCount(), 3u);
  EXPECT_TRUE(repo->integrityOk());
  const auto all = repo->query();
  ASSERT_EQ(all.size(), 3u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].key(), chunks[i].key());
  EXPECT_EQ(repo->query("f1", "6").size(), 1u);
  EXPECT_EQ(repo->query(std::nullopt, "4").size(), 1u);
  EXPECT_EQ(repo->query("f1").size(), 3u);
  EXPECT_TRUE(repo->query("f4").empty());
}

TEST(Repository, RejectsAFileThatIsNotOne) {
  test::TempDir dir;
  const auto file = dir.write("not.db", "this is not a database, just text that is long enough to look like one\n");
  EXPECT_THROW(openStore(file), std::runtime_error);
}

TEST(Repository, TwoProcessesWritingAtOnceLoseNothing) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  { const auto init = openStore(file); }
  constexpr int kPerWriter = 150;
  std::vector<pid_t> kids;
  for (int w = 0; w < 2; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      try {
        const auto repo = openStore(file);
        for (int i = 0; i < kPerWriter; ++i) repo->storeChunks({synthetic(w, i), synthetic(w, (i + 1) % kPerWriter)});
        _exit(0);
      } catch (...) {
        _exit(1);
      }
    }
    kids.push_back(pid);
  }
  for (pid_t k : kids) {
    int status = 0;
    waitpid(k, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const auto repo = openStore(file);
  EXPECT_EQ(repo->chunkCount(), 2u * kPerWriter);
  EXPECT_TRUE(repo->integrityOk());
}

TEST(Repository, WriterKilledMidwayLeavesEveryCommittedChunk) {
  test::TempDir dir;
  const auto file = dir.path() / "scs.db";
  { const auto init = openStore(file); }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    const auto repo = openStore(file);
    for (int i = 0;; ++i) {
      repo->storeChunks({synthetic(7, i)});
      const int committed = i + 1;
      if (write(fds[1], &committed, sizeof committed) != sizeof committed) _exit(1);
    }
  }
  close(fds[1]);
  int committed = 0, last = 0;
  while (last < 200 && read(fds[0], &committed, sizeof committed) == sizeof committed) last = committed;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  while (read(fds[0], &committed, sizeof committed) == sizeof committed) last = committed;  // drain
  close(fds[0]);
  EXPECT_TRUE(WIFSIGNALED(status));
  const auto repo = openStore(file);
  EXPECT_TRUE(repo->integrityOk());
  EXPECT_GE(repo->chunkCount(), static_cast<std::size_t>(last));      // every reported commit is there
  EXPECT_LE(repo->chunkCount(), static_cast<std::size_t>(last) + 1);  // at most the one in flight
}

TEST(ChunksCommand, HarvestListExportImport) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const auto repo = (dir.path() / "scs.db").string();
  const std::vector<std::string> problem{"--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string()};
  auto run = [&](std::vector<std::string> args) { return test::runCli(args); };
  std::vector<std::string> harvest{"chunks", "harvest", "--repo", repo, "--solution", (ex / "solution.json").string()};
  harvest.insert(harvest.end(), problem.begin(), problem.end());
  auto r = run(harvest);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("harvested 3 distinct chunks: 3 new"), std::string::npos) << r.out;
  r = run(harvest);
  EXPECT_NE(r.out.find("0 new, 3 already"), std::string::npos) << r.out;
  r = run({"chunks", "list", "--repo", repo, "--robot-type", "6"});
  EXPECT_NE(r.out.find("1 chunks"), std::string::npos) << r.out;
  const auto file = (dir.path() / "chunks.json").string();
  ASSERT_EQ(run({"chunks", "export", "--repo", repo, "--out", file}).exitCode, 0);
  const auto other = (dir.path() / "other.db").string();
  r = run({"chunks", "import", "--repo", other, file});
  EXPECT_NE(r.out.find("imported 3 chunks: 3 new"), std::string::npos) << r.out;
  const auto a = openStore(repo), b = openStore(other);
  const auto ca = a->query(), cb = b->query();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t i = 0; i < ca.size(); ++i) EXPECT_EQ(ca[i].key(), cb[i].key());
  // The text format both ways, through the command.
  const auto textFile = (dir.path() / "chunks.txt").string();
  ASSERT_EQ(run({"chunks", "export", "--repo", repo, "--format", "text", "--out", textFile}).exitCode, 0);
  const auto third = (dir.path() / "third.db").string();
  r = run({"chunks", "import", "--repo", third, textFile});
  EXPECT_NE(r.out.find("imported 3 chunks: 3 new"), std::string::npos) << r.out << r.err;
  expectSameChunks(openStore(third)->query(), ca);
  // An invalid solution is refused, and nothing is stored.
  std::vector<std::string> bad{"chunks",     "harvest",
                               "--repo",     other,
                               "--team",     (test::conformanceDir() / "team.yaml").string(),
                               "--task",     (test::conformanceDir() / "task.yaml").string(),
                               "--solution", (test::conformanceDir() / "cases/invalid_cycle.json").string()};
  EXPECT_EQ(run(bad).exitCode, 3);
  EXPECT_EQ(b->chunkCount(), 3u);
}

}  // namespace
}  // namespace sbcorla
