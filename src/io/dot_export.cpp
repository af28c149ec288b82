#include "sbcorla/io/dot_export.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sbcorla/model/solution_figures.hpp"

extern char** environ;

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

/// Runs argv with stdout/stderr sent to /dev/null; returns the exit status (-1 on failure).
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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

bool graphvizAvailable() { return run({"dot", "-V"}) == 0; }

bool renderDot(const std::filesystem::path& dotFile, const std::filesystem::path& outFile, const std::string& format) {
  const auto tmp = outFile.string() + ".tmp." + std::to_string(::getpid());
  if (run({"dot", "-T" + format, dotFile.string(), "-o", tmp}) != 0) {
    ::unlink(tmp.c_str());
    return false;
  }
  return std::rename(tmp.c_str(), outFile.c_str()) == 0;
}

}  // namespace sbcorla
