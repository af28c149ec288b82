#include "support/fixtures.hpp"

#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "support/paths.hpp"

namespace sbcorla::test {

Problem dissertation() {
  const auto dir = sourceDir() / "examples" / "dissertation";
  return readProblem(dir / "team.yaml", dir / "task.yaml");
}

TeamSolution dissertationSolution(const Problem& dissertation) {
  const auto dir = sourceDir() / "examples" / "dissertation";
  return resolveSolution(dissertation, readSolutionFile(dir / "solution.json")).solution;
}

std::string dump(const ValidationReport& report) {
  std::string s;
  for (const auto& v : report.violations) s += "[" + std::string(ruleName(v.rule)) + "] " + v.message + "\n";
  return s;
}

}  // namespace sbcorla::test
