// The files under examples/ are part of the documentation: they must stay valid and keep
// the hand-computed figures their README states.

#include <gtest/gtest.h>

#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

TEST(Examples, DissertationExampleMatchesTables3_1And3_2) {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  const Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  ASSERT_EQ(p.team.robotCount(), 5u);
  // Robot types of Table 3.1, and the schemas each robot has.
  const std::vector<std::string> types = {"6", "6", "5", "5", "4"};
  for (RobotId r = 0; r < 5; ++r) EXPECT_EQ(p.team.robot(r).type, types[r]);
  auto has = [&](const char* robot, const char* schema) {
    return p.team.hasSchema(*p.team.findRobot(robot), *p.team.findSchema(schema));
  };
  EXPECT_TRUE(has("r1", "cs_own"));
  EXPECT_FALSE(has("r1", "ps1_gps"));
  EXPECT_TRUE(has("r3", "ps1_gps"));
  EXPECT_FALSE(has("r3", "ps5"));
  EXPECT_TRUE(has("r5", "ps1_laser"));
  EXPECT_TRUE(has("r5", "ps5"));
  EXPECT_FALSE(has("r5", "ps1_gps"));
}

TEST(Examples, DissertationHandBuiltSolutionCosts17) {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  const Problem p = readProblem(dir / "team.yaml", dir / "task.yaml");
  const auto report = checkSolution(p, readSolutionFile(dir / "solution.json"));
  ASSERT_TRUE(report.valid());
  EXPECT_NEAR(report.figures.cost, 17.0, 1e-9);
  EXPECT_TRUE(report.figures.complete);
  EXPECT_NEAR(report.figures.successProbability, 0.722276097748, 1e-9);
}

}  // namespace
}  // namespace sbcorla
