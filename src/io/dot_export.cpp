#include "sbcorla/io/dot_export.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla {

namespace {

std::string dotQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";  // a line break inside a Graphviz label
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Runs argv with stdout/stderr sent to /dev/null; returns the exit status (-1 when it
/// cannot start, -2 when killed past the time limit). The child is killed when this thread
/// ends (PR_SET_PDEATHSIG): a command killed while drawing leaves no Graphviz behind.
int run(const std::vector<std::string>& args, double timeLimitSeconds = 10) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeLimitSeconds);
  int status = 0;
  for (auto pause = std::chrono::milliseconds(1);; pause = std::min(pause * 2, std::chrono::milliseconds(50))) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0) return -1;
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -2;
    }
    std::this_thread::sleep_for(pause);
  }
  if (!WIFEXITED(status)) return -1;
  return WEXITSTATUS(status) == 127 ? -1 : WEXITSTATUS(status);
}

}  // namespace

std::string solutionToDot(const Problem& problem, const TeamSolution& solution) {
  const Team& team = problem.team;
  const SolutionFigures f = computeFigures(problem, solution);
  std::string out = "digraph team_solution {\n  rankdir=LR;\n  compound=true;\n";
  out += "  node [shape=box, style=rounded, fontname=\"Helvetica\", fontsize=10];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  out += "  label=" +
         dotQuoted(f.complete ? "complete solution"
                              : std::to_string(f.assigned.size()) + " of " + std::to_string(team.robotCount()) +
                                    " robots assigned") +
         ";\n";
  std::vector<std::vector<std::uint32_t>> byRobot(team.robotCount());
  for (std::uint32_t i = 0; i < solution.nodes.size(); ++i) byRobot[solution.nodes[i].robot].push_back(i);
  const std::set<RobotId> assigned(f.assigned.begin(), f.assigned.end());
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    const Robot& robot = team.robot(r);
    out += "  subgraph " + dotQuoted("cluster_" + robot.id) + " {\n";
    out += "    label=" + dotQuoted(robot.id + " (type " + robot.type + ")") + ";\n    style=rounded; color=gray60;\n";
    for (auto i : byRobot[r]) {
      const SchemaInstance& n = solution.nodes[i];
      std::string label = team.schema(n.schema).name;
      if (n.role != Role::None) label += "\n" + std::string(roleName(n.role));
      if (n.about != kNoId) label += "\nabout " + team.robot(n.about).id;
      const bool comm = team.schema(n.schema).isCommunication();
      out += "    " + dotQuoted(solution.name(team, NodeRef::instance(i))) + " [label=" + dotQuoted(label) +
             (comm ? ", style=\"rounded,filled\", fillcolor=lightyellow" : "") + "];\n";
    }
    const bool ok = assigned.count(r) > 0;
    out += "    " + dotQuoted("goal:" + robot.id) + " [label=" + dotQuoted("goal " + robot.id) +
           ", shape=" + (ok ? "doubleoctagon" : "octagon, style=dashed, color=gray50") + "];\n";
    out += "  }\n";
  }
  for (const SolutionEdge& e : solution.edges) {
    const bool link =
        !e.from.isGoal() && !e.to.isGoal() && solution.nodes[e.from.index].robot != solution.nodes[e.to.index].robot;
    out += "  " + dotQuoted(solution.name(team, e.from)) + " -> " + dotQuoted(solution.name(team, e.to)) +
           " [label=" + dotQuoted(team.infoType(e.info).name) + (link ? ", style=dashed, color=blue" : "") + "];\n";
  }
  out += "}\n";
  return out;
}

std::size_t drawnNodeCount(const Problem& problem, const TeamSolution& solution) {
  return solution.nodes.size() + problem.team.robotCount();
}

bool graphvizAvailable() { return run({"dot", "-V"}) == 0; }

RenderOutcome renderDot(const std::filesystem::path& dotFile, const std::filesystem::path& outFile,
                        const std::string& format, double timeLimitSeconds) {
  if (!graphvizAvailable()) return RenderOutcome::GraphvizMissing;
  removeStaleTemporaries(outFile);
  const std::filesystem::path tmp = temporaryPathFor(outFile);
  const int rc = run({"dot", "-T" + format, dotFile.string(), "-o", tmp.string()}, timeLimitSeconds);
  if (rc != 0 || std::rename(tmp.c_str(), outFile.c_str()) != 0) {
    ::unlink(tmp.c_str());
    return rc == -2 ? RenderOutcome::TimedOut : RenderOutcome::Failed;
  }
  return RenderOutcome::Rendered;
}

}  // namespace sbcorla
