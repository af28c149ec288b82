#pragma once
// The specification's example written into a fresh temporary folder: what the CLI tests
// run the command on.

#include <filesystem>
#include <string>
#include <vector>

#include "support/paths.hpp"

namespace sbcorla::test {

struct SpecExampleFiles {
  TempDir dir;
  std::filesystem::path team, task, solution;
  SpecExampleFiles() {
    const auto ex = specExample();
    team = dir.write("team.yaml", ex.team);
    task = dir.write("task.yaml", ex.task);
    solution = dir.write("sol.json", ex.solution);
  }
  [[nodiscard]] std::filesystem::path at(const std::string& name) const { return dir.path() / name; }
  /// `solve` on the example writing `out`, with `more` arguments after.
  [[nodiscard]] std::vector<std::string> solveArgs(const std::filesystem::path& out,
                                                   const std::vector<std::string>& more) const {
    std::vector<std::string> args{"solve", "--team", team.string(), "--task", task.string(), "--out", out.string()};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
};

}  // namespace sbcorla::test
