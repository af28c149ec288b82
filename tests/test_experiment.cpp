// sbcorla experiment: study files, the resumable CSV, the runner, the CLI command.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sbcorla/experiment/csv_log.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/study.hpp"
#include "sbcorla/io/input_error.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using ::testing::HasSubstr;

// A and D at 3-4 robots: CA, RA and ECA (through learn_then_eca), two seeds, 1 s each.
const char* const kTinyStudy = R"(study: tiny
description: the CI study
quick:
  - kind: solve
    series: time
    apps: [A, D]
    robots: [3, 4]
    seeds: [1, 2]
    algorithms: [ca, ra]
    time_limit: 1
  - kind: learn_then_eca
    series: costs
    apps: [A, D]
    robots: [4]
    seeds: [1, 2]
    params: {population: 30, generations: 4}
    time_limit: 1
    online_time_limit: 1
  - kind: learn
    series: mutation
    apps: [A]
    robots: [4]
    seeds: [1]
    grid: {mutation_rate: [0, 0.1]}
    params: {population: 30, generations: 3}
    trace: true
    time_limit: 1
full:
  - kind: solve
    apps: [A]
    robots: [5]
    seeds: [1]
    algorithms: [ca]
)";
constexpr std::size_t kTinyRuns = 16 + 4 + 2;

std::string errorOf(const std::string& text, const std::string& variant = "quick") {
  try {
    (void)parseStudy(text, "bad.yaml", variant);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::multiset<std::string> keysOf(const std::filesystem::path& csv) {
  const CsvTable t = readCsv(csv);
  std::multiset<std::string> keys;
  for (const auto& row : t.rows) keys.insert(joinKey(std::vector<std::string>(row.begin(), row.begin() + 9)));
  return keys;
}

std::set<std::string> studyKeys(const Study& s) {
  std::set<std::string> keys;
  for (const RunSpec& r : s.runs) keys.insert(r.key());
  return keys;
}

TEST(Study, ExpandsBlocksGridsAndZips) {
  const Study s = parseStudy(kTinyStudy, "tiny.yaml", "quick");
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.variant, "quick");
  ASSERT_EQ(s.runs.size(), kTinyRuns);
  EXPECT_EQ(studyKeys(s).size(), kTinyRuns);
  EXPECT_EQ(s.runs.front().key(), "solve|time|A|3|1|ca|{}|1|");
  EXPECT_EQ(s.runs.back().paramsText(), R"({"generations":3,"mutation_rate":0.1,"population":30})");
  EXPECT_EQ(parseStudy(kTinyStudy, "tiny.yaml", "full").runs.size(), 1U);

  const Study z = parseStudy(R"(quick:
  - kind: learn
    apps: [C]
    robots: [5]
    seeds: [1]
    grid: {population: [10, 20]}
    zip: {weight_complexity: [0, 0.4], weight_robots: [0.8, 0.4]}
)",
                             "zip.yaml", "quick");
  ASSERT_EQ(z.runs.size(), 4U);
  EXPECT_EQ(z.name, "zip");
  EXPECT_EQ(z.runs[1].paramsText(), R"({"population":10,"weight_complexity":0.4,"weight_robots":0.4})");
}

TEST(Study, BadFilesNameTheLineAndTheKey) {
  const std::string head = "quick:\n  - kind: solve\n    apps: [A]\n    seeds: [1]\n";
  EXPECT_THAT(errorOf(head + "    robots: [3]\n    algorithms: [ca]\n    robotz: 4\n"),
              HasSubstr("bad.yaml:7:5: block: unknown key 'robotz'"));
  EXPECT_THAT(errorOf(head + "    robots: [3]\n    algorithms: [ca, cx]\n"),
              HasSubstr("bad.yaml:6:22: unknown algorithm 'cx' (available: ca, ra, sensors, el, eca, era,"));
  EXPECT_THAT(
      errorOf("quick:\n  - kind: solve\n    apps: [A, E]\n    robots: [3]\n    seeds: [1]\n    algorithms: [ca]\n"),
      HasSubstr("bad.yaml:3:15: apps: 'E' is not an application"));
  EXPECT_THAT(errorOf(head + "    robots: [3, -4]\n    algorithms: [ca]\n"),
              HasSubstr("bad.yaml:5:17: robots must be between 1 and 100000, got -4"));
  EXPECT_THAT(
      errorOf("quick:\n  - kind: solve\n    apps: [D]\n    seeds: [1]\n    robots: [2]\n    algorithms: [ca]\n"),
      HasSubstr("bad.yaml:5:14: application D:"));
  EXPECT_THAT(errorOf(head + "    robots: [3]\n    algorithms: [ra]\n    params: {trails: 3}\n"),
              HasSubstr("bad.yaml:7:13: bad parameters: ra: unknown parameter 'trails'"));
  EXPECT_THAT(errorOf("quick:\n  - kind: learn\n    apps: [A]\n    robots: [3]\n    seeds: [1]\n    grid: "
                      "{mutation_rate: [0.1, 2]}\n"),
              HasSubstr("bad.yaml:6:11: bad parameters: mutation rate (-m) must be in [0, 1], got 2"));
  EXPECT_THAT(errorOf(head + "    robots: [3]\n    algorithms: [eca]\n"), HasSubstr("use a learn_then_eca block"));
  EXPECT_THAT(errorOf(head + "    robots: [3]\n    algorithms: [ca]\n    time_limit: 0\n"),
              HasSubstr("bad.yaml:7:17: time_limit must be > 0"));
  EXPECT_THAT(errorOf("quick:\n  - kind: sovle\n"),
              HasSubstr("bad.yaml:2:11: kind must be solve, learn or learn_then_eca"));
  EXPECT_THAT(errorOf(kTinyStudy, "huge"), HasSubstr("variant must be quick or full"));
  EXPECT_THAT(errorOf("full:\n  - kind: learn\n    apps: [A]\n    robots: [3]\n    seeds: [1]\n"),
              HasSubstr("bad.yaml:1:1: the study has no 'quick' variant"));
  EXPECT_THAT(errorOf("quick: []\nquik: []\n"), HasSubstr("bad.yaml:2:1: study: unknown key 'quik'"));
  EXPECT_THAT(errorOf(head + "    robots: [3, 3]\n    algorithms: [ca]\n"),
              HasSubstr("is already listed by the block at line 2"));
}

TEST(Study, OptionalAlgorithmsMissingFromTheBuildAreLeftOutWithAWarning) {
  const Study s = parseStudy(
      "quick:\n  - kind: solve\n    apps: [A]\n    robots: [3]\n    seeds: [1]\n    algorithms: [ca]\n"
      "    optional_algorithms: [no_such_solver]\n",
      "opt.yaml", "quick");
  ASSERT_EQ(s.runs.size(), 1U);
  ASSERT_EQ(s.warnings.size(), 1U);
  EXPECT_THAT(s.warnings[0], HasSubstr("opt.yaml:7: optional algorithm 'no_such_solver' is not in this build"));
}

// What rank 0 sends another rank (cluster/distributed_study.cpp): every field, exactly, for
// every run of the project's studies and of the tiny one.
TEST(RunSpec, JsonRoundTripsEveryField) {
  std::vector<RunSpec> runs = parseStudy(kTinyStudy, "tiny.yaml", "quick").runs;
  for (const auto& file : std::filesystem::directory_iterator(test::sourceDir() / "experiments"))
    if (file.path().extension() == ".yaml")
      for (const char* variant : {"quick", "full"})
        for (const RunSpec& r : loadStudy(file.path(), variant).runs) runs.push_back(r);
  ASSERT_GT(runs.size(), 100U);
  std::set<std::string> options;
  for (const RunSpec& r : runs) {
    const RunSpec back = runSpecFromJson(nlohmann::json::parse(toJson(r).dump()));
    EXPECT_EQ(back.key(), r.key());
    EXPECT_EQ(back.timeLimit, r.timeLimit);
    EXPECT_EQ(back.onlineTimeLimit, r.onlineTimeLimit);
    EXPECT_EQ(back.params, r.params);
    EXPECT_EQ(back.testSeed(), r.testSeed());
    options.insert(r.optionsText());
  }
  EXPECT_GE(options.size(), 3U);  // first, trace, other, online=...: the options are exercised
  EXPECT_THROW((void)runSpecFromJson(nlohmann::json{{"kind", "solve"}}), std::invalid_argument);
  nlohmann::json wrong = toJson(runs.front());
  wrong["app"] = "Z";
  EXPECT_THROW((void)runSpecFromJson(wrong), std::invalid_argument);
}

TEST(CsvLog, QuotesRoundTripAndHalfWrittenLinesAreDropped) {
  for (const std::string cell : {"plain", "a,b", R"({"k":1,"m":"x"})", "say \"hi\"", ""})
    EXPECT_EQ(parseCsvLine(csvEscape(cell) + "," + csvEscape(cell)), (std::vector<std::string>{cell, cell}));
  const test::TempDir dir;
  const auto file = dir.path() / "log.csv";
  {
    CsvLog log(file, {"a", "b"});
    log.append({"1", "x,y"});
    log.append({"2", "z"});
  }
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 2);  // "2,z\n" -> "2,"
  {
    CsvLog log(file, {"a", "b"});
    EXPECT_TRUE(log.truncatedPartialLine());
    ASSERT_EQ(log.existingRows().size(), 1U);
    EXPECT_EQ(log.existingRows()[0][1], "x,y");
    log.append({"3", "w"});
  }
  EXPECT_EQ(test::readText(file), "a,b\n1,\"x,y\"\n3,w\n");
  try {
    CsvLog other(file, {"a", "c"});
    ADD_FAILURE() << "a different header was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("at column 2 ('b' instead of 'c')"));
  }
}

class TinyStudy : public ::testing::Test {
 protected:
  StudySummary run(unsigned jobs, const std::atomic<bool>* cancel = nullptr,
                   std::function<void(const StudyProgress&)> progress = {}) {
    CsvLog log(csv, recordColumns());
    RunnerOptions o;
    o.jobs = jobs;
    o.cancel = cancel;
    o.progress = std::move(progress);
    o.scratchDir = dir.path() / "scratch";
    return runStudy(study, log, o);
  }
  void expectCompleteAndValid() const {
    const CsvTable t = readCsv(csv);
    ASSERT_EQ(t.header, recordColumns());
    const auto keys = keysOf(csv);
    EXPECT_EQ(keys.size(), kTinyRuns);
    EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()), studyKeys(study)) << "duplicates or strays";
    for (const auto& row : t.rows) {
      EXPECT_EQ(row[t.column("valid")], "true") << joinKey(row) << ": " << row[t.column("note")];
      EXPECT_NE(row[t.column("status")], "error") << row[t.column("note")];
    }
  }

  test::TempDir dir;
  std::filesystem::path csv = dir.path() / "out" / "tiny-quick.csv";
  Study study = parseStudy(kTinyStudy, "tiny.yaml", "quick");
};

TEST_F(TinyStudy, RunsEndToEndEveryRowValidAndARerunAddsNothing) {
  const StudySummary s = run(2);
  EXPECT_FALSE(s.cancelled);
  EXPECT_EQ(s.progress.done, kTinyRuns);
  EXPECT_EQ(s.progress.invalid, 0U);
  expectCompleteAndValid();
  const CsvTable t = readCsv(csv);
  for (const auto& row : t.rows) {
    if (row[0] == "solve") {
      EXPECT_EQ(row[t.column("complete")], "true") << joinKey(row);
    } else {
      EXPECT_NE(row[t.column("el_assigned")], "");
    }
    if (row[0] == "learn") {
      EXPECT_TRUE(std::filesystem::file_size(csv.parent_path() / row[t.column("trace_file")]) > 0);
    }
  }
  const std::string before = test::readText(csv);
  const StudySummary again = run(2);
  EXPECT_EQ(again.progress.skipped, kTinyRuns);
  EXPECT_EQ(again.progress.done, 0U);
  EXPECT_EQ(test::readText(csv), before);
}

TEST_F(TinyStudy, CostsDoNotDependOnTheNumberOfJobs) {
  run(1);
  const CsvTable one = readCsv(csv);
  std::filesystem::remove(csv);
  run(2);
  const CsvTable two = readCsv(csv);
  std::map<std::string, std::string> a, b;
  const auto cost = one.column("cost"), assigned = one.column("assigned");
  for (const auto& r : one.rows) a[joinKey({r.begin(), r.begin() + 9})] = r[cost] + "/" + r[assigned];
  for (const auto& r : two.rows) b[joinKey({r.begin(), r.begin() + 9})] = r[cost] + "/" + r[assigned];
  EXPECT_EQ(a, b);
}

TEST_F(TinyStudy, ACancelledStudyResumesWhereItStopped) {
  std::atomic<bool> cancel{false};
  const StudySummary first = run(1, &cancel, [&](const StudyProgress& p) {
    if (p.done == 5) cancel.store(true);
  });
  EXPECT_TRUE(first.cancelled);
  EXPECT_EQ(keysOf(csv).size(), 5U);
  const StudySummary rest = run(2);
  EXPECT_EQ(rest.progress.skipped, 5U);
  EXPECT_EQ(rest.progress.done, kTinyRuns - 5);
  expectCompleteAndValid();
}

TEST_F(TinyStudy, AKilledStudyWithAHalfWrittenRowResumes) {
  run(2);
  // As if killed while writing row 8: seven complete rows and half of the eighth.
  const std::string text = test::readText(csv);
  std::size_t cut = 0;
  for (int line = 0; line < 8; ++line) cut = text.find('\n', cut) + 1;
  const std::size_t eighth = text.find('\n', cut);
  std::filesystem::resize_file(csv, cut + (eighth - cut) / 2);
  {
    CsvLog reopened(csv, recordColumns());
    EXPECT_TRUE(reopened.truncatedPartialLine());
    EXPECT_EQ(reopened.existingRows().size(), 7U);
  }
  const StudySummary rest = run(2);
  EXPECT_EQ(rest.progress.skipped, 7U);
  EXPECT_EQ(rest.progress.done, kTinyRuns - 7);
  expectCompleteAndValid();
}

TEST(ExperimentCli, RunsResumesAndReportsBadStudies) {
  const test::TempDir dir;
  const auto studyFile = dir.write("tiny.yaml", kTinyStudy);
  const auto csv = dir.path() / "tiny.csv";
  auto r = test::runCli({"experiment", "--study", studyFile.string(), "--out", csv.string(), "--jobs", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("22 runs, 0 already in"));
  EXPECT_EQ(keysOf(csv).size(), kTinyRuns);
  const CsvTable t = readCsv(csv);
  for (const auto& row : t.rows) EXPECT_EQ(row[t.column("valid")], "true") << row[t.column("note")];

  r = test::runCli({"experiment", "--study", studyFile.string(), "--out", csv.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("22 runs, 22 already in"));
  EXPECT_EQ(keysOf(csv).size(), kTinyRuns);

  r = test::runCli(
      {"experiment", "--study", studyFile.string(), "--out", csv.string(), "--variant", "full", "--dry-run"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("pending solve ca A5 s1"));

  const auto bad = dir.write("bad.yaml",
                             "quick:\n  - kind: solve\n    apps: [A]\n    robots: [3]\n    seeds: [1]\n"
                             "    algorithms: [exact_typo]\n");
  r = test::runCli({"experiment", "--study", bad.string(), "--out", (dir.path() / "bad.csv").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:6:18: unknown algorithm 'exact_typo'"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad.csv"));
}

extern "C" char** environ;

TEST(ExperimentCli, ASigkilledStudyResumesWithExactlyTheFullSetOfRows) {
  // Twelve RA runs of 0.25 s each (more trials than fit), one at a time: killed with SIGKILL
  // once three rows are on disk, then resumed.
  const test::TempDir dir;
  const auto studyFile = dir.write("slow.yaml", R"(quick:
  - kind: solve
    apps: [A]
    robots: [6]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
    algorithms: [ra]
    params: {trials: 1000000000}
    time_limit: 0.25
)");
  const auto csv = dir.path() / "slow.csv";
  const std::string cli = test::cliPath().string();
  std::vector<std::string> args{cli, "experiment", "--study", studyFile.string(), "--out", csv.string(), "--jobs", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, cli.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  std::size_t rows = 0;
  int status = 0;
  bool exited = false;
  while (rows < 3 && !exited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (std::filesystem::exists(csv)) rows = keysOf(csv).size();
    exited = waitpid(pid, &status, WNOHANG) == pid;
  }
  ASSERT_FALSE(exited) << "the study finished before it could be killed";
  ::kill(pid, SIGKILL);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status));
  const std::size_t written = keysOf(csv).size();
  EXPECT_GE(written, 3U);
  EXPECT_LT(written, 12U);

  const auto r = test::runCli({"experiment", "--study", studyFile.string(), "--out", csv.string(), "--jobs", "2"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(fmt::format("12 runs, {} already in", written)));
  const auto keys = keysOf(csv);
  EXPECT_EQ(keys.size(), 12U);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), 12U) << "a run was written twice";
}

TEST(ExperimentStudies, EveryShippedStudyLoadsInBothVariants) {
  for (const auto& entry : std::filesystem::directory_iterator(test::sourceDir() / "experiments")) {
    if (entry.path().extension() != ".yaml") continue;
    for (const char* variant : {"quick", "full"}) {
      SCOPED_TRACE(entry.path().filename().string() + " " + variant);
      const Study s = loadStudy(entry.path(), variant);
      EXPECT_FALSE(s.runs.empty());
      EXPECT_FALSE(s.figures.empty());
    }
  }
}

}  // namespace
}  // namespace sbcorla
