// Solution files (spec section 4): reading, resolving names, writing, round trips.

#include <gtest/gtest.h>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "support/paths.hpp"
#include "support/solution_builder.hpp"

namespace sbcorla {
namespace {

Problem specProblem() {
  const auto ex = test::specExample();
  auto parsed = parseTeamText(ex.team, "team.yaml");
  Task task = parseTaskText(ex.task, "task.yaml", parsed.team);
  return Problem{std::move(parsed.team), std::move(task)};
}

TEST(SolutionFile, SpecExampleIsValidWithCost9_5) {
  const Problem p = specProblem();
  const auto doc = parseSolutionText(test::specExample().solution, "sol.json");
  EXPECT_EQ(doc.algorithm, "ca");
  EXPECT_EQ(doc.nodes.size(), 5u);
  EXPECT_EQ(doc.edges.size(), 6u);
  EXPECT_DOUBLE_EQ(doc.stats.at("iterations").get<double>(), 120);
  const auto report = checkSolution(p, doc);
  ASSERT_TRUE(report.valid());
  EXPECT_NEAR(report.figures.cost, 9.5, 1e-9);
  ASSERT_EQ(report.figures.assigned.size(), 2u);
  EXPECT_EQ(p.team.robot(report.figures.assigned[0]).id, "r1");
  EXPECT_EQ(p.team.robot(report.figures.assigned[1]).id, "r5");
}

TEST(SolutionFile, WriteThenReadRoundTrips) {
  const Problem p = specProblem();
  const auto doc = parseSolutionText(test::specExample().solution, "sol.json");
  const auto resolved = resolveSolution(p, doc);
  ASSERT_TRUE(resolved.problems.empty());
  test::TempDir dir;
  const auto file = dir.path() / "out.json";
  writeSolutionFile(file, p, resolved.solution, "hand", {{"note", "round trip"}});
  const auto again = readSolutionFile(file);
  EXPECT_EQ(again.algorithm, "hand");
  EXPECT_EQ(again.stats.at("note"), "round trip");
  const auto back = resolveSolution(p, again);
  EXPECT_EQ(back.solution.nodes, resolved.solution.nodes);
  EXPECT_EQ(back.solution.edges, resolved.solution.edges);
  EXPECT_EQ(back.solution.labels, resolved.solution.labels);
  const auto report = checkSolution(p, again);  // written figures agree with the graph
  EXPECT_TRUE(report.valid());
}

TEST(SolutionFile, EmptySolutionIsWrittenAsTheSpecSays) {
  const Problem p = specProblem();
  const auto j = solutionToJson(p, TeamSolution{}, "ca");
  EXPECT_TRUE(j.at("nodes").empty());
  EXPECT_TRUE(j.at("edges").empty());
  EXPECT_TRUE(j.at("assigned").empty());
  EXPECT_EQ(j.at("complete"), false);
  EXPECT_EQ(j.at("cost"), 0.0);
  EXPECT_EQ(j.at("success_probability"), 1.0);
  EXPECT_EQ(j.at("format"), kSolutionFormat);
}

// The file is written without building the document tree: the same bytes as the library's
// dump of it, whatever the solution holds.
void expectTextIsTheDocumentsDump(const Problem& p, const TeamSolution& s, const nlohmann::json& stats) {
  EXPECT_EQ(solutionText(p, s, "ca", stats), solutionToJson(p, s, "ca", stats).dump(1) + "\n");
}

TEST(SolutionFile, TextIsTheDocumentsDumpByteForByte) {
  Problem spec = specProblem();
  const auto resolved = resolveSolution(spec, parseSolutionText(test::specExample().solution, "sol.json"));
  const nlohmann::json stats = {
      {"iterations", 3}, {"nested", {{"a", {1, 2.5, "x\"y"}}}}, {"empty", nlohmann::json::array()}};
  expectTextIsTheDocumentsDump(spec, resolved.solution, stats);
  expectTextIsTheDocumentsDump(spec, TeamSolution{}, nlohmann::json::object());
  // A goal edge without instances' labels, and judged_with with a floor and estimates.
  spec.task.minSuccess = 0.5;
  spec.estimates.set(0, resolved.solution.nodes.front().schema, 0.75);
  expectTextIsTheDocumentsDump(spec, resolved.solution, stats);
  for (const Application app : {Application::A, Application::B, Application::C, Application::D}) {
    Problem p = generateApplication(app, 8, 3);
    CaParams one;
    one.trials = 1;
    const SolveResult r = CaSolver(one).solve(p, Termination{});
    ASSERT_FALSE(r.solution.nodes.empty());
    expectTextIsTheDocumentsDump(p, r.solution, r.stats.toJson());
    // Labels (a start file's node ids) the escaping must get right: quotes, backslashes,
    // control and non-ASCII characters.
    TeamSolution labelled = r.solution;
    for (std::size_t i = 0; i < labelled.nodes.size(); ++i)
      labelled.labels.push_back("n\"" + std::to_string(i) + "\\\t\u00e9\x01");
    expectTextIsTheDocumentsDump(p, labelled, r.stats.toJson());
  }
}

TEST(SolutionFile, GeneratedIdsAreUniqueAndRoleAboutOnlyWhereDefined) {
  const Problem p = specProblem();
  test::SolutionBuilder b(p);
  const auto l5 = b.node("r5", "ps1_laser");
  b.goal(l5, "r5", "f1");
  const auto j = solutionToJson(p, b.solution(), "x");
  ASSERT_EQ(j.at("nodes").size(), 1u);
  EXPECT_EQ(j.at("nodes")[0].at("id"), "n0");
  EXPECT_FALSE(j.at("nodes")[0].contains("role"));
  EXPECT_FALSE(j.at("nodes")[0].contains("about"));
  EXPECT_EQ(j.at("edges")[0].at("to"), "goal:r5");
}

struct BadSolution {
  std::string name, text, message;
};

class BadSolutionFile : public ::testing::TestWithParam<BadSolution> {};

TEST_P(BadSolutionFile, IsAnInputErrorAndExitsTwo) {
  const auto& c = GetParam();
  try {
    (void)parseSolutionText(c.text, "sol.json");
    FAIL() << "accepted " << c.text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
  test::TempDir dir;
  const auto ex = test::specExample();
  const auto team = dir.write("team.yaml", ex.team);
  const auto task = dir.write("task.yaml", ex.task);
  const auto sol = dir.write("sol.json", c.text);
  const auto r = test::runCli({"check", "--team", team.string(), "--task", task.string(), "--solution", sol.string()});
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("sol.json"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BadSolutionFile,
    ::testing::Values(
        BadSolution{"NotJson", "{\"format\": \"sbcorla-solution/1\",\n \"nodes\": [,]}", "not valid JSON"},
        BadSolution{"NotAnObject", "[1, 2]", "solution must be a JSON object"},
        BadSolution{"WrongFormat", R"({"format": "other/2", "nodes": [], "edges": []})", "format must be"},
        BadSolution{"MissingFormat", R"({"nodes": [], "edges": []})", "missing 'format'"},
        BadSolution{"UnknownTopKey", R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [], "cots": 1})",
                    "unknown key 'cots'"},
        BadSolution{"NodesNotAList", R"({"format": "sbcorla-solution/1", "nodes": {}, "edges": []})",
                    "'nodes' must be a list"},
        BadSolution{"NodeWithoutSchema",
                    R"({"format": "sbcorla-solution/1", "nodes": [{"id": "a", "robot": "r1"}], "edges": []})",
                    "missing 'schema'"},
        BadSolution{
            "NodeUnknownKey",
            R"({"format": "sbcorla-solution/1", "nodes": [{"id": "a", "robot": "r1", "schema": "ps3", "abut": "r3"}], "edges": []})",
            "unknown key 'abut'"},
        BadSolution{
            "BadRole",
            R"({"format": "sbcorla-solution/1", "nodes": [{"id": "a", "robot": "r1", "schema": "cs_own", "role": "transmit"}], "edges": []})",
            "role must be 'send' or 'receive'"},
        BadSolution{"EdgeWithoutInfo",
                    R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [{"from": "a", "to": "b"}]})",
                    "missing 'info'"},
        BadSolution{"CostNotANumber", R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [], "cost": "9.5"})",
                    "'cost' must be a number"},
        BadSolution{"AssignedNotStrings",
                    R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [], "assigned": [1]})",
                    "robot ids as strings"},
        BadSolution{
            "EmptyId",
            R"({"format": "sbcorla-solution/1", "nodes": [{"id": "", "robot": "r1", "schema": "ps3"}], "edges": []})",
            "'id' must not be empty"}),
    [](const auto& p) { return p.param.name; });

TEST(SolutionFile, JsonSyntaxErrorNamesTheLine) {
  try {
    (void)parseSolutionText("{\n\"format\": \"sbcorla-solution/1\",\n\"nodes\": [,]\n}", "sol.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

TEST(SolutionFile, NumberOverflowIsAnInputError) {
  // Found by fuzz/fuzz_solution_reader: nlohmann throws out_of_range, not parse_error.
  EXPECT_THROW(
      parseSolutionText("66666666666666646666666000000000000000000E00000000000000000000000000066660000", "s.json"),
      InputError);
  EXPECT_THROW(
      parseSolutionText(R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [], "cost": 1e999})", "s.json"),
      InputError);
}

TEST(SolutionFile, ARepeatedKeyIsAnInputErrorNamingTheLine) {
  // The parser kept the last of the two, silently.
  try {
    (void)parseSolutionText(
        "{\"format\": \"sbcorla-solution/1\", \"nodes\": [], \"edges\": [],\n\"cost\": 1,\n\"cost\": 2}", "twice.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("the key \"cost\" appears twice"), std::string::npos) << e.what();
  }
}

TEST(SolutionFile, TextAfterANulByteIsNotIgnored) {
  // Found by fuzz_chunk_import: nlohmann's parser ends the input at a NUL, so "6\0{..." read as 6.
  std::string text = "{\"format\": \"sbcorla-solution/1\", \"nodes\": [], \"edges\": []}\n";
  text += '\0';
  text += "garbage";
  try {
    (void)parseSolutionText(text, "nul.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("NUL byte"), std::string::npos) << e.what();
  }
  EXPECT_EQ(duplicateKeyIn("}}]] {\"a\": 1, \"a\"").key, "a");  // any text, never out of bounds
}

TEST(JsonText, ARepeatedKeyIsFoundInItsOwnObjectOnly) {
  const auto found = [](std::string_view text) { return duplicateKeyIn(text); };
  EXPECT_EQ(found(R"({"a": 1, "b": {"a": 2}, "c": [{"a": 3}, {"a": 4}], "d": "a", "e": {"d": "e"}})").offset,
            std::string_view::npos);
  EXPECT_EQ(found(R"([{"a": 1}, {"a": 1}, [], {}, "x", 2])").offset, std::string_view::npos);
  EXPECT_EQ(found(R"({"k\"ey": 1, "k\\ey": 2, "a,b": {"a": [1, {"a": 1}]}, "a": 0})").offset, std::string_view::npos);
  const std::string nested = R"({"x": [{"y": 1, "z": {"y": 2, "y": 3}}]})";
  const auto twice = found(nested);
  EXPECT_EQ(twice.key, "y");
  EXPECT_EQ(twice.offset, nested.rfind("\"y\""));
  EXPECT_EQ(found(R"({"cost": 1, "\u0063ost": 2})").key, "cost");  // the same key, spelled with an escape
  EXPECT_EQ(found(R"({"a": {}, "b": [], "a": null})").key, "a");   // after closed levels, in the outer object
}

TEST(SolutionFile, DeepNestingAndInvalidUtf8AreInputErrorsNamingTheLine) {
  // A `stats` nested 100,000 deep crashed `check`, `chunks harvest` and `--start` (SIGSEGV).
  const std::string deep =
      "{\"format\": \"sbcorla-solution/1\", \"nodes\": [], \"edges\": [],\n\"stats\": " + std::string(100000, '[') +
      std::string(100000, ']') + "}";
  try {
    (void)parseSolutionText(deep, "deep.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("nested deeper than 256 levels"), std::string::npos) << e.what();
  }
  // 256 levels are fine, as `stats` is free-form.
  const std::string fine =
      "{\"format\": \"sbcorla-solution/1\", \"nodes\": [], \"edges\": [], \"stats\": " + std::string(255, '[') +
      std::string(255, ']') + "}";
  EXPECT_NO_THROW((void)parseSolutionText(fine, "fine.json"));
  try {
    (void)parseSolutionText(
        "{\"format\": \"sbcorla-solution/1\",\n\"algorithm\": \"r\xff\", \"nodes\": [], \"edges\": []}", "bytes.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("not UTF-8"), std::string::npos) << e.what();
  }
}

TEST(SolutionFile, TheCommandsRefuseADeepSolutionWithExit2) {
  test::TempDir dir;
  const auto file =
      dir.write("deep.json", "{\"format\": \"sbcorla-solution/1\", \"nodes\": [], \"edges\": [], \"stats\": " +
                                 std::string(100000, '{') + "}");
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const test::CliResult r = test::runCli({"check", "--team", (ex / "team.yaml").string(), "--task",
                                          (ex / "task.yaml").string(), "--solution", file.string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("deep.json:1"), std::string::npos) << r.err;
}

TEST(SolutionFile, UnknownNamesAreReferenceViolations) {
  const Problem p = specProblem();
  const auto doc = parseSolutionText(R"({"format": "sbcorla-solution/1",
    "nodes": [{"id": "a", "robot": "r9", "schema": "ps1_gps"}, {"id": "b", "robot": "r3", "schema": "ps77"},
              {"id": "c", "robot": "r3", "schema": "ps1_gps"}, {"id": "c", "robot": "r3", "schema": "ps1_gps"},
              {"id": "d", "robot": "r5", "schema": "ps5", "about": "r42"}],
    "edges": [{"from": "c", "to": "goal:r8", "info": "f1"}, {"from": "zz", "to": "goal:r3", "info": "f1"},
              {"from": "c", "to": "goal:r3", "info": "f99"}]})",
                                     "sol.json");
  const auto report = checkSolution(p, doc);
  EXPECT_FALSE(report.valid());
  std::vector<std::string> refs;
  for (const auto& v : report.violations)
    if (v.rule == Rule::Reference) refs.push_back(v.message);
  const std::vector<std::string> expected = {"unknown robot 'r9'",
                                             "unknown schema 'ps77'",
                                             "'c' is used twice",
                                             "unknown robot 'r42'",
                                             "'goal:r8': no such robot",
                                             "'zz': no node has this id",
                                             "unknown information type 'f99'"};
  for (const auto& e : expected) {
    bool found = false;
    for (const auto& m : refs) found = found || m.find(e) != std::string::npos;
    EXPECT_TRUE(found) << e;
  }
}

}  // namespace
}  // namespace sbcorla
