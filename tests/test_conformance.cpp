// Every case of the conformance manifest (tests/data/conformance, the repository's copy of
// the specification's cases): the verdict, cost and assigned robots it lists, and for invalid cases the rule broken on
// purpose, named with the same nodes and robots as the reference message.

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

struct Case {
  std::string file, team, task, rule, reference;
  bool valid = false;
  double cost = 0;
  std::vector<std::string> assigned;
};

std::vector<Case> manifest() {
  const auto j = nlohmann::json::parse(test::readText(test::conformanceDir() / "manifest.json"));
  std::vector<Case> out;
  for (const auto& c : j) {
    Case k;
    k.file = c.at("case");
    k.team = c.at("team");
    k.task = c.at("task");
    k.valid = c.at("valid");
    if (k.valid) {
      k.cost = c.at("cost");
      k.assigned = c.at("assigned").get<std::vector<std::string>>();
    } else {
      k.rule = c.at("rule");
      k.reference = c.at("reference_message");
    }
    out.push_back(k);
  }
  return out;
}

std::set<std::string> words(const std::string& s) {
  static const std::regex word("[A-Za-z0-9_]+");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), word); it != std::sregex_iterator(); ++it)
    out.insert(it->str());
  return out;
}

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, ValidatorReproducesTheVerdict) {
  const Case& c = GetParam();
  const auto dir = test::conformanceDir();
  const Problem problem = readProblem(dir / c.team, dir / c.task);
  const SolutionDocument doc = readSolutionFile(dir / c.file);
  const ValidationReport report = checkSolution(problem, doc);
  std::string all;
  for (const auto& v : report.violations) all += "[" + std::string(ruleName(v.rule)) + "] " + v.message + "\n";
  ASSERT_EQ(report.valid(), c.valid) << all;
  if (c.valid) {
    EXPECT_NEAR(report.figures.cost, c.cost, 1e-6);
    std::vector<std::string> ids;
    for (RobotId r : report.figures.assigned) ids.push_back(problem.team.robot(r).id);
    auto expected = c.assigned;
    std::sort(expected.begin(), expected.end());
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids, expected);
    return;
  }
  // The rule broken on purpose is reported, and one of its messages names the same
  // nodes and robots as the reference wording.
  std::set<std::string> names;
  for (const auto& n : doc.nodes) names.insert(n.id);
  for (const auto& r : problem.team.robots()) names.insert(r.id);
  std::set<std::string> wanted;
  for (const auto& w : words(c.reference))
    if (names.count(w)) wanted.insert(w);
  bool found = false;
  for (const auto& v : report.violations) {
    if (ruleName(v.rule) != c.rule) continue;
    const auto got = words(v.message);
    found = found || std::includes(got.begin(), got.end(), wanted.begin(), wanted.end());
  }
  EXPECT_TRUE(found) << "expected a [" << c.rule << "] violation naming the same things as: " << c.reference
                     << "\ngot:\n"
                     << all;
}

TEST_P(Conformance, CheckCommandExitStatus) {
  const Case& c = GetParam();
  const auto dir = test::conformanceDir();
  const auto r = test::runCli({"check", "--team", (dir / c.team).string(), "--task", (dir / c.task).string(),
                               "--solution", (dir / c.file).string()});
  EXPECT_EQ(r.exitCode, c.valid ? 0 : 1) << r.out << r.err;
  EXPECT_EQ(r.out.rfind(c.valid ? "valid\n" : "invalid:", 0), 0u) << r.out;
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = std::filesystem::path(info.param.file).stem().string();
  std::replace_if(
      n.begin(), n.end(), [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); }, '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(Manifest, Conformance, ::testing::ValuesIn(manifest()), caseName);

TEST(Conformance, ManifestIsNotEmptyAndCoversEveryRule) {
  const auto cases = manifest();
  std::set<std::string> rules;
  for (const auto& c : cases)
    if (!c.valid) rules.insert(c.rule);
  EXPECT_GE(cases.size(), 20u);
  for (const char* r : {"subject", "about", "feed", "idle", "sensor", "goal", "edge", "link", "instance", "cycle",
                        "figures", "mth", "mss"})
    EXPECT_TRUE(rules.count(r)) << r;
}

// Where the specification's folder is beside the checkout (developers and CI), the copy
// must not have drifted from it: scripts/refresh_test_data.sh brings it up to date.
TEST(Conformance, RepositoryCopyMatchesTheSpecification) {
  const auto shared = test::sharedDir() / "conformance";
  if (!std::filesystem::is_directory(shared)) GTEST_SKIP() << "no specification folder beside the checkout";
  std::set<std::string> ours, theirs;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::conformanceDir()))
    if (e.is_regular_file()) ours.insert(std::filesystem::relative(e.path(), test::conformanceDir()).string());
  for (const auto& e : std::filesystem::recursive_directory_iterator(shared))
    if (e.is_regular_file()) theirs.insert(std::filesystem::relative(e.path(), shared).string());
  EXPECT_EQ(ours, theirs) << "run scripts/refresh_test_data.sh";
  for (const auto& f : theirs) {
    if (ours.count(f)) {
      EXPECT_EQ(test::readText(test::conformanceDir() / f), test::readText(shared / f)) << f;
    }
  }
}

}  // namespace
}  // namespace sbcorla
