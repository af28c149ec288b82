// The SCS repository: chunks stored once, queried by output and robot type, JSON round
// trips, several processes writing at once, and a writer killed mid-way.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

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

/// Every chunk's key and figures, in storage order, and the evidence, as one text to compare.
std::string figuresText(const std::string& location) {
  const auto store = openStore(location, StoreAccess::ReadOnly);
  std::string out;
  for (const StoredChunk& s : store->queryStored()) {
    const ChunkUsage& u = s.usage;
    out += fmt::format("{} {} {} {} {} {}\n", s.chunk.key(), u.harvested, u.used, u.lastUsed, u.trials, u.successes);
  }
  std::vector<std::string> rows;
  for (const EvidenceRow& e : store->evidence())
    rows.push_back(fmt::format("{}/{}/{} {} {}", e.schema, e.robotType, e.robot, e.trials, e.successes));
  std::sort(rows.begin(), rows.end());
  for (const std::string& row : rows) out += row + "\n";
  return out;
}

TEST(ChunksCommand, ExportImportIsLosslessAndMergesIntoAStoreThatHasIt) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const std::string from = (dir.path() / "from.db").string(), to = (dir.path() / "to.db").string();
  const std::vector<std::string> harvest{"chunks", "harvest", "--repo", from,         "--team",
                                         team,     "--task",  task,     "--solution", (ex / "solution.json").string()};
  ASSERT_EQ(test::runCli(harvest).exitCode, 0);
  ASSERT_EQ(test::runCli(harvest).exitCode, 0);  // harvested twice
  const auto solved = test::runCli({"solve", "--algo", "eca", "--repo", from, "--team", team, "--task", task, "--out",
                                    (dir.path() / "eca.json").string()});
  ASSERT_EQ(solved.exitCode, 0) << solved.err;
  {
    const auto store = openStore(from);
    const auto chunks = store->query();
    store->recordOutcomes({{chunks.at(1), 5, 4}});
    store->addEvidence({{"ps1_gps", "5", "r3", 4, 1}, {"ps_cam", "2", "r1", 2, 2}});
  }
  const std::string figures = figuresText(from);
  std::int64_t used = 0;
  for (const StoredChunk& s : openStore(from, StoreAccess::ReadOnly)->queryStored()) used += s.usage.used;
  ASSERT_GT(used, 0) << "the solve's uses were not counted:\n" << figures;
  const auto exported = [&](const std::string& repo, const std::string& name) {
    const std::string file = (dir.path() / name).string();
    const auto r = test::runCli({"chunks", "export", "--repo", repo, "--out", file});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return file;
  };
  const std::string first = exported(from, "from.json");
  auto r = test::runCli({"chunks", "import", first, "--repo", to});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("imported 2 rows of accommodation's evidence"), std::string::npos) << r.out;
  EXPECT_EQ(figuresText(to), figures);
  EXPECT_EQ(test::readText(exported(to, "to.json")), test::readText(first));
  const auto doc = nlohmann::json::parse(test::readText(first));
  EXPECT_EQ(doc.at("format"), "sbcorla-chunks/2");
  EXPECT_EQ(doc.at("evidence").size(), 2u);
  // Again into the store that has it all: the counts add up, the last use stays.
  ASSERT_EQ(test::runCli({"chunks", "import", first, "--repo", to}).exitCode, 0);
  const auto twice = openStore(to, StoreAccess::ReadOnly);
  const auto once = openStore(from, StoreAccess::ReadOnly)->queryStored();
  const auto both = twice->queryStored();
  ASSERT_EQ(both.size(), once.size());
  for (std::size_t i = 0; i < once.size(); ++i) {
    EXPECT_EQ(both[i].usage.harvested, 2 * once[i].usage.harvested);
    EXPECT_EQ(both[i].usage.used, 2 * once[i].usage.used);
    EXPECT_EQ(both[i].usage.lastUsed, once[i].usage.lastUsed);
    EXPECT_EQ(both[i].usage.successes, 2 * once[i].usage.successes);
  }
  EXPECT_EQ(twice->coalitionCount(), openStore(from, StoreAccess::ReadOnly)->coalitionCount());
  // An older export (sbcorla-chunks/1, no evidence) imports as it always did: one harvest
  // each, no uses, the trials and successes kept.
  auto older = doc;
  older["format"] = "sbcorla-chunks/1";
  older.erase("evidence");
  const std::string olderFile = dir.write("older.json", older.dump()).string(), third = (dir.path() / "c.db").string();
  ASSERT_EQ(test::runCli({"chunks", "import", olderFile, "--repo", third}).exitCode, 0);
  const auto old = openStore(third, StoreAccess::ReadOnly);
  for (const StoredChunk& s : old->queryStored()) {
    EXPECT_EQ(s.usage.harvested, 1);
    EXPECT_EQ(s.usage.used, 0);
  }
  const ChunkRecords kept = old->records(), had = openStore(from, StoreAccess::ReadOnly)->records();
  ASSERT_EQ(kept.size(), had.size());
  for (const auto& [key, record] : had) EXPECT_EQ(kept.at(key).successes, record.successes);
  EXPECT_TRUE(old->evidence().empty());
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
