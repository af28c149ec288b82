// What a killed or stuck write leaves behind: the temporary files of a writer killed with
// SIGKILL are removed by the next write to the same output, and a Graphviz drawing never
// outlives the command that started it nor runs past its limits.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "support/paths.hpp"
#include "support/spec_example_files.hpp"

extern char** environ;

namespace sbcorla {
namespace {

namespace fs = std::filesystem;

/// The PID of a process that has ended (and been reaped): no process has it now.
pid_t deadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

std::string tmpName(const std::string& base, pid_t pid, int n) {
  return "." + base + ".tmp." + std::to_string(pid) + "." + std::to_string(n);
}

/// Whether `pid` is a process that still runs (a zombie has ended).
bool running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

TEST(InterruptedWrites, TheNextWriteRemovesTheTemporariesOfAKilledWriterOnly) {
  test::TempDir dir;
  const pid_t dead = deadPid();
  const fs::path out = dir.path() / "out.json";
  const fs::path stale = dir.write(tmpName("out.json", dead, 0), "half");
  const fs::path stale2 = dir.write(tmpName("out.json", dead, 7), "half");
  const fs::path live = dir.write(tmpName("out.json", ::getppid(), 0), "being written");  // a running writer
  const fs::path otherOutput = dir.write(tmpName("other.json", dead, 0), "another output's");
  const fs::path lookalike = dir.write(".out.json.tmp.x.0", "not ours");
  writeFileAtomically(out, "new\n");
  EXPECT_EQ(test::readText(out), "new\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale2));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(otherOutput));
  EXPECT_TRUE(fs::exists(lookalike));
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names.size(), 4U);  // out.json, the live writer's, the other output's, the look-alike
}

TEST(InterruptedWrites, ACommandsOutputClearsWhatAKilledRunOfItLeft) {
  test::SpecExampleFiles f;
  const fs::path out = f.at("plan.json");
  const fs::path stale = f.dir.write(tmpName("plan.json", deadPid(), 3), "{\"half\":");
  const auto r = test::runCli(f.solveArgs(out, {"--algo", "ca"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_NE(test::readText(out).find("\"format\""), std::string::npos);
}

/// A directory holding a fake `dot` that records its PID and sleeps, first on PATH.
struct SlowGraphviz {
  test::TempDir bin;
  fs::path pidFile;
  std::string oldPath;
  SlowGraphviz() : pidFile(bin.path() / "dot.pid"), oldPath(std::getenv("PATH") ? std::getenv("PATH") : "") {
    // `dot -V` answers at once; a drawing records the PID and sleeps in the same process.
    const fs::path dot =
        bin.write("dot", "#!/bin/sh\n[ \"$1\" = -V ] && exit 0\necho $$ > '" + pidFile.string() + ".tmp'\nmv '" +
                             pidFile.string() + ".tmp' '" + pidFile.string() + "'\nexec sleep 60\n");
    fs::permissions(dot, fs::perms::owner_all);
    ::setenv("PATH", (bin.path().string() + ":" + oldPath).c_str(), 1);
  }
  ~SlowGraphviz() { ::setenv("PATH", oldPath.c_str(), 1); }
  SlowGraphviz(const SlowGraphviz&) = delete;
  SlowGraphviz& operator=(const SlowGraphviz&) = delete;
  /// The drawing's PID once it has started (0 after 10 s without it).
  [[nodiscard]] pid_t waitForDrawing() const {
    for (int i = 0; i < 1000 && !fs::exists(pidFile); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return fs::exists(pidFile) ? static_cast<pid_t>(std::stol(test::readText(pidFile))) : 0;
  }
};

TEST(InterruptedWrites, ADrawingPastItsTimeLimitIsStoppedAndWritesNothing) {
  SlowGraphviz slow;
  test::TempDir dir;
  const fs::path dotFile = dir.write("s.dot", "digraph { a -> b }\n"), svg = dir.path() / "s.svg";
  EXPECT_EQ(renderDot(dotFile, svg, "svg", 0.3), RenderOutcome::TimedOut);
  const pid_t drawing = slow.waitForDrawing();
  ASSERT_GT(drawing, 0);
  EXPECT_FALSE(running(drawing));
  EXPECT_FALSE(fs::exists(svg));
  for (const auto& e : fs::directory_iterator(dir.path())) EXPECT_EQ(e.path().filename(), "s.dot");
}

TEST(InterruptedWrites, ACheckKilledWhileDrawingLeavesNoGraphvizRunning) {
  SlowGraphviz slow;
  test::SpecExampleFiles f;
  std::vector<std::string> args{test::cliPath().string(),
                                "check",
                                "--team",
                                f.team.string(),
                                "--task",
                                f.task.string(),
                                "--solution",
                                f.solution.string(),
                                "--dot",
                                f.at("s.dot").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t check = 0;
  ASSERT_EQ(posix_spawn(&check, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const pid_t drawing = slow.waitForDrawing();
  ASSERT_GT(drawing, 0);
  ASSERT_TRUE(running(drawing));
  ::kill(check, SIGKILL);
  int status = 0;
  ::waitpid(check, &status, 0);
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {  // the kernel signals the orphan at once; allow a slow reaper
    gone = !running(drawing);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "graphviz (pid " << drawing << ") outlived the killed check";
  EXPECT_FALSE(fs::exists(f.at("s.svg")));
}

TEST(InterruptedWrites, ADrawingPastTheNodeLimitWritesTheDotFileOnly) {
  test::SpecExampleFiles f;
  const auto r = test::runCli({"check", "--team", f.team.string(), "--task", f.task.string(), "--solution",
                               f.solution.string(), "--dot", f.at("s.dot").string(), "--svg-max-nodes", "3"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(test::readText(f.at("s.dot")).find("digraph"), std::string::npos);
  EXPECT_FALSE(fs::exists(f.at("s.svg")));
  EXPECT_NE(r.err.find("more than --svg-max-nodes 3"), std::string::npos) << r.err;
  const auto bad = test::runCli({"check", "--team", f.team.string(), "--task", f.task.string(), "--solution",
                                 f.solution.string(), "--dot", f.at("s.dot").string(), "--svg-max-nodes", "-1"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
}

}  // namespace
}  // namespace sbcorla
