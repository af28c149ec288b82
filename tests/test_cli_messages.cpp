// The command's answers to bad command lines: exit 2, one "error: ..." format, values and
// ranges as the user wrote them, the same refusal for every algorithm; --version; and the
// reports that must agree with themselves (check on an invalid solution).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/spec_example_files.hpp"

namespace sbcorla {
namespace {

namespace fs = std::filesystem;

struct Files : test::SpecExampleFiles {
  [[nodiscard]] std::vector<std::string> solve(const std::vector<std::string>& more) const {
    return solveArgs(dir.path() / "out.json", more);
  }
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CliMessages, ParserErrorsCarryTheErrorPrefix) {
  const auto r = test::runCli({"solve", "--bogus"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0U) << r.err;
}

TEST(CliMessages, TimeLimitNanIsBadInput) {
  Files f;
  const auto r = test::runCli(f.solve({"--time-limit", "nan"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "error: --time-limit: must be a finite number, got nan")) << r.err;
}

TEST(CliMessages, NegativeSeedsAreRefusedAsWritten) {
  Files f;
  auto r = test::runCli({"generate", "--app", "A", "--seed", "-1", "--out", (f.dir.path() / "g").string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "--seed: must be a non-negative integer, got -1")) << r.err;
  EXPECT_FALSE(fs::exists(f.dir.path() / "g"));
  r = test::runCli(f.solve({"--algo", "ra", "--seed", "-5"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "--seed: must be a non-negative integer, got -5")) << r.err;
  EXPECT_FALSE(has(r.err, "18446744073709551611")) << r.err;
}

TEST(CliMessages, AnOptionTheAlgorithmDoesNotTakeIsRefusedTheSameWayForEach) {
  Files f;
  for (const std::vector<std::string>& given : std::vector<std::vector<std::string>>{
           {"--algo", "ca", "--seed", "3"}, {"--algo", "ca", "--gap", "0.1"}, {"--algo", "ra", "--population", "10"}}) {
    const auto r = test::runCli(f.solve(given));
    EXPECT_EQ(r.exitCode, 2) << given[3];
    EXPECT_TRUE(has(r.err, "error: " + given[2] + " applies to --algo ")) << r.err;
    EXPECT_TRUE(has(r.err, "only (got --algo " + given[1] + ")")) << r.err;
  }
}

TEST(CliMessages, RangesPrintAsTheDocsWriteThem) {
  Files f;
  const auto r = test::runCli(f.solve({"--mss", "0"}));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "--mss: must be > 0, got 0")) << r.err;
  EXPECT_LT(r.err.size(), 200U) << r.err;
}

TEST(CliMessages, AStartNamingAnUnknownRobotIsBadInput) {
  Files f;
  std::string text = test::readText(f.solution);
  for (std::size_t at = text.find("\"r1\""); at != std::string::npos; at = text.find("\"r1\"", at))
    text.replace(at, 4, "\"zz\"");
  const fs::path start = f.dir.write("start.json", text);
  const auto r = test::runCli(f.solve({"--algo", "exact", "--start", start.string()}));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_TRUE(has(r.err, "error: " + start.string() + ": --start must be")) << r.err;
}

TEST(CliMessages, VersionOnTheCommandAndEverySubcommand) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--version"}, {"solve", "--version"}, {"check", "--version"}, {"chunks", "list", "--version"}}) {
    const auto r = test::runCli(args);
    EXPECT_EQ(r.exitCode, 0) << args.front();
    EXPECT_EQ(r.out.rfind("sbcorla ", 0), 0U) << r.out;
    EXPECT_TRUE(has(r.out, ".")) << r.out;
  }
}

TEST(CliMessages, CheckNeverCallsAnInvalidSolutionComplete) {
  const auto dir = test::conformanceDir();
  const auto r = test::runCli({"check", "--team", (dir / "team.yaml").string(), "--task", (dir / "task.yaml").string(),
                               "--solution", (dir / "cases/invalid_about_missing.json").string()});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(has(r.out, "invalid")) << r.out;
  EXPECT_FALSE(has(r.out, "complete: ")) << r.out;
  EXPECT_FALSE(has(r.out, "assigned: ")) << r.out;
}

TEST(CliMessages, DeepYamlAndNulBytesAreNamedWithTheirLine) {
  Files f;
  const fs::path deep = f.dir.write("deep.yaml", "a: " + std::string(10000, '[') + std::string(10000, ']') + "\n");
  auto r =
      test::runCli({"check", "--team", deep.string(), "--task", f.task.string(), "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "error: " + deep.string() + ":1:")) << r.err;
  EXPECT_TRUE(has(r.err, "YAML nested too deeply")) << r.err;
  const fs::path nul = f.dir.write("nul.yaml", std::string("robots:\n  - \"a\\") + '\0' + "p\"\n");
  r = test::runCli({"check", "--team", nul.string(), "--task", f.task.string(), "--solution", f.solution.string()});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(has(r.err, "error: " + nul.string() + ":2:")) << r.err;
  EXPECT_TRUE(has(r.err, "a NUL byte")) << r.err;
}

TEST(CliMessages, LearnProgressEndsWithTheSolutionTheFinalLineReports) {
  Files f;
  const auto r = test::runCli({"learn", "--team", f.team.string(), "--task", f.task.string(), "--repo",
                               (f.dir.path() / "r.db").string(), "-p", "20", "-g", "3", "--progress"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string last = r.err.substr(r.err.rfind('[', r.err.size() - 2));
  const auto assigned = last.find("assigned "), slash = last.find('/'), cost = last.find("cost ");
  ASSERT_NE(cost, std::string::npos) << r.err;
  const std::string n = last.substr(assigned + 9, slash - assigned - 9);
  const std::string c = last.substr(cost + 5, last.find('\n', cost) - cost - 5);
  EXPECT_TRUE(has(r.out, "best solution over all generations: " + n + " of 3 robots assigned, cost " + c + "\n"))
      << r.err << r.out;
}

}  // namespace
}  // namespace sbcorla
