// The sbcorla command as a user runs it: check on the spec's example, --json, --dot/SVG,
// generate for every application, usage errors.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

struct SpecFiles {
  test::TempDir dir;
  std::filesystem::path team, task, solution;
  SpecFiles() {
    const auto ex = test::specExample();
    team = dir.write("team.yaml", ex.team);
    task = dir.write("task.yaml", ex.task);
    solution = dir.write("sol.json", ex.solution);
  }
};

TEST(Cli, CheckSpecExamplePrintsValidAssignedAndCost) {
  SpecFiles f;
  const auto r =
      test::runCli({"check", "--team", f.team.string(), "--task", f.task.string(), "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("valid\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("assigned: r1 r5 (2 of 3 robots)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cost: 9.5\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complete: no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("success probability: 0.876159"), std::string::npos) << r.out;
}

TEST(Cli, CheckJsonOutput) {
  SpecFiles f;
  const auto r = test::runCli(
      {"check", "--team", f.team.string(), "--task", f.task.string(), "--solution", f.solution.string(), "--json"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("valid"), true);
  EXPECT_EQ(j.at("assigned"), (nlohmann::json{"r1", "r5"}));
  EXPECT_NEAR(j.at("cost").get<double>(), 9.5, 1e-9);
  EXPECT_TRUE(j.at("violations").empty());
}

TEST(Cli, CheckListsEveryViolationAndExitsOne) {
  const auto dir = test::conformanceDir();
  const auto r = test::runCli({"check", "--team", (dir / "team.yaml").string(), "--task", (dir / "task.yaml").string(),
                               "--solution", (dir / "cases/invalid_about_missing.json").string()});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.out.find("[about] node g1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[figures] reported cost 0 != 12.5"), std::string::npos) << r.out;
}

TEST(Cli, DotGroupsNodesByRobotAndLabelsEdges) {
  SpecFiles f;
  const auto dot = f.dir.path() / "sol.dot";
  const auto r = test::runCli({"check", "--team", f.team.string(), "--task", f.task.string(), "--solution",
                               f.solution.string(), "--dot", dot.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string text = test::readText(dot);
  for (const char* part : {"subgraph \"cluster_r1\"", "subgraph \"cluster_r3\"", "subgraph \"cluster_r5\"",
                           "\"n3\" -> \"n4\" [label=\"f2\", style=dashed", "\"n0\" -> \"goal:r5\" [label=\"f1\"]",
                           "label=\"r5 (type 4)\"", "cs_other\\nsend\\nabout r1"})
    EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
  // n0..n2 sit in r5's cluster, n4 in r1's.
  const auto r5 = text.find("cluster_r5"), r1 = text.find("cluster_r1");
  EXPECT_GT(text.find("\"n0\" [label"), r5);
  EXPECT_LT(text.find("\"n4\" [label"), r5);
  EXPECT_GT(text.find("\"n4\" [label"), r1);
  if (graphvizAvailable()) {
    const std::string svg = test::readText(f.dir.path() / "sol.svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("goal r1"), std::string::npos);
  }
}

TEST(Cli, HelpAndUsageErrors) {
  EXPECT_EQ(test::runCli({"--help"}).exitCode, 0);
  const auto h = test::runCli({"check", "--help"});
  EXPECT_EQ(h.exitCode, 0);
  EXPECT_NE(h.out.find("--solution"), std::string::npos);
  EXPECT_EQ(test::runCli({}).exitCode, 2);
  EXPECT_EQ(test::runCli({"frobnicate"}).exitCode, 2);
  EXPECT_EQ(test::runCli({"check", "--team"}).exitCode, 2);
  test::TempDir dir;
  const auto bad = test::runCli({"generate", "--app", "Z", "--robots", "5", "--out", (dir.path() / "x").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--app must be A, B, C or D, got 'Z'"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x"));
  EXPECT_EQ(test::runCli({"generate", "--app", "A", "--robots", "0", "--out", (dir.path() / "y").string()}).exitCode,
            2);
}

class GenerateApp : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(GenerateApp, WritesFilesThatParseWithTheRightSize) {
  const auto& [app, robots] = GetParam();
  test::TempDir dir;
  const auto out = dir.path() / "gen";
  const auto r = test::runCli(
      {"generate", "--app", app, "--robots", std::to_string(robots), "--seed", "3", "--out", out.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Problem p = readProblem(out / "team.yaml", out / "task.yaml");
  EXPECT_EQ(p.team.robotCount(), static_cast<std::size_t>(robots));
  EXPECT_FALSE(p.task.required.empty());
  // Same command, same files.
  const auto out2 = dir.path() / "gen2";
  ASSERT_EQ(test::runCli(
                {"generate", "--app", app, "--robots", std::to_string(robots), "--seed", "3", "--out", out2.string()})
                .exitCode,
            0);
  EXPECT_EQ(test::readText(out / "team.yaml"), test::readText(out2 / "team.yaml"));
  EXPECT_EQ(test::readText(out / "task.yaml"), test::readText(out2 / "task.yaml"));
}

INSTANTIATE_TEST_SUITE_P(AllApps, GenerateApp,
                         ::testing::Combine(::testing::Values("A", "B", "C", "D"), ::testing::Values(5, 25, 100)),
                         [](const auto& p) { return std::get<0>(p.param) + std::to_string(std::get<1>(p.param)); });

// The command under signals: a long search started in a child process, then signalled once
// it runs (the wait is for the run to start, nothing is asserted about time).
struct Running {
  pid_t pid = -1;
  /// `errors`: where the command's stderr goes (default: /dev/null).
  explicit Running(const std::vector<std::string>& args, const std::filesystem::path& errors = "/dev/null") {
    pid = ::fork();
    if (pid == 0) {
      std::vector<char*> argv;
      std::string cli = test::cliPath().string();
      argv.push_back(cli.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      const int devnull = ::open("/dev/null", O_WRONLY);
      const int err = ::open(errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(devnull, STDOUT_FILENO);
      ::dup2(err, STDERR_FILENO);
      ::execv(cli.c_str(), argv.data());
      ::_exit(127);
    }
  }
  int waitExit() const {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
};

/// Whether the process catches SIGINT and SIGTERM yet (/proc/PID/status, SigCgt).
bool catchesStopSignals(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (SIGINT - 1) & 1U) && (mask >> (SIGTERM - 1) & 1U);
    }
  return false;
}

/// RA with no end but the signal on a generated team of `robots`: its final validation
/// and file take long enough at 1,000 robots for a second signal to arrive before them.
std::vector<std::string> longSolve(const test::TempDir& dir, int robots) {
  const auto team = dir.path() / "team";
  EXPECT_EQ(test::runCli(
                {"generate", "--app", "A", "--robots", std::to_string(robots), "--seed", "1", "--out", team.string()})
                .exitCode,
            0);
  return {"solve",
          "--team",
          (team / "team.yaml").string(),
          "--task",
          (team / "task.yaml").string(),
          "--algo",
          "ra",
          "--trials",
          "1000000000",
          "--time-limit",
          "600",
          "--out",
          (dir.path() / "s.json").string()};
}

TEST(Cli, SigtermWritesTheBestSolutionLikeSigint) {
  for (const int signal : {SIGTERM, SIGINT}) {
    test::TempDir dir;
    const Running run(longSolve(dir, 20));
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ::kill(run.pid, signal);
    EXPECT_EQ(run.waitExit(), 0) << "signal " << signal;
    const auto out = dir.path() / "s.json";
    ASSERT_TRUE(std::filesystem::exists(out)) << "signal " << signal;
    const auto stats = nlohmann::json::parse(std::ifstream(out))["stats"];
    EXPECT_EQ(stats["stopped_by"], "cancelled") << "signal " << signal;
    const auto team = dir.path() / "team";
    EXPECT_EQ(test::runCli({"check", "--team", (team / "team.yaml").string(), "--task", (team / "task.yaml").string(),
                            "--solution", out.string()})
                  .exitCode,
              0);
  }
}

TEST(Cli, ASecondSignalExitsAtOnceWithoutWriting) {
  test::TempDir dir;
  const Running run(longSolve(dir, 1000));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // The first asks the search to stop; the second, while it validates and writes its best,
  // ends the process (apart, so that they are not merged into one pending signal).
  ::kill(run.pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(run.pid, SIGINT);
  const int code = run.waitExit();
  if (code == 0) GTEST_SKIP() << "the run wrote its solution between the two signals";
  EXPECT_EQ(code, 128 + SIGINT);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "s.json"));
}

TEST(Cli, SimulateInterruptedWritesTheEpisodesDoneSoFar) {
  // SIGINT and SIGTERM killed it with no message and no CSV.
  for (const int signal : {SIGTERM, SIGINT}) {
    test::TempDir dir;
    const auto scenario = dir.write("long.yaml", "generate: {app: A, robots: 10}\nepisodes: 1000000\n");
    const auto csv = dir.path() / "episodes.csv", err = dir.path() / "err";
    const Running run({"simulate", "--scenario", scenario.string(), "--out", csv.string()}, err);
    const auto started = std::chrono::steady_clock::now();
    while (!catchesStopSignals(run.pid) && std::chrono::steady_clock::now() - started < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // some episodes
    ::kill(run.pid, signal);
    EXPECT_EQ(run.waitExit(), 0) << "signal " << signal;  // as solve: the work done so far written, exit 0
    const std::string message = test::readText(err);
    EXPECT_NE(message.find("interrupted: "), std::string::npos) << message;
    EXPECT_NE(message.find(" episodes done (accommodation "), std::string::npos) << message;
    EXPECT_NE(message.find("their rows written to " + csv.string()), std::string::npos) << message;
    ASSERT_TRUE(std::filesystem::exists(csv)) << "signal " << signal;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("mode,episode,robots,", 0), 0U) << line;
    int rows = 0;
    while (std::getline(in, line)) {
      ++rows;
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 10U) << line;
      EXPECT_EQ(cells[0], "accommodation") << line;  // the modes run one after the other
      EXPECT_EQ(cells[1], std::to_string(rows)) << line;
      EXPECT_EQ(cells[2], "10") << line;
      for (std::size_t i = 3; i < cells.size(); ++i) EXPECT_NO_THROW((void)std::stod(cells[i])) << line;
    }
    EXPECT_GT(rows, 0) << "signal " << signal;
    EXPECT_LT(rows, 1000000);
    EXPECT_NE(message.find(fmt::format(
                  "interrupted: {} episodes done (accommodation {}, none 0, oracle 0 of 1000000 each)", rows, rows)),
              std::string::npos)
        << message;
  }
}

}  // namespace
}  // namespace sbcorla
