// One test per rule of spec section 2: a bad file gives an error naming the file, the line
// and the value, the CLI exits 2, and nothing is written.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

// Line numbers matter: each case below edits one of these lines.
const std::vector<std::string> kBaseTeam = {
    /* 1*/ "name: base",
    /* 2*/ "sensors:",
    /* 3*/ "  gps: {cost: 2.0}",
    /* 4*/ "  camera: {cost: 2.0}",
    /* 5*/ "  comm: {}",
    /* 6*/ "info_types:",
    /* 7*/ "  f1: {about: self, doc: own position}",
    /* 8*/ "  f2: {about: other, doc: a teammate's position}",
    /* 9*/ "  f3: {about: other}",
    /*10*/ "schemas:",
    /*11*/ "  - {name: ps1, kind: perceptual, sensors: [gps], inputs: [], output: f1, cost: 1.0, success: 0.99}",
    /*12*/ "  - {name: ps3, kind: perceptual, sensors: [camera], inputs: [f1, f3], output: f2, cost: 1.0}",
    /*13*/ "  - {name: cs, kind: communication, sensors: [comm], send: f2, receive: f1, cost: 0.5}",
    /*14*/ "robots:",
    /*15*/ "  - {id: r1, sensors: [comm]}",
    /*16*/ "  - {id: r2, sensors: [gps, comm], type: t2}",
    /*17*/ "limits:",
    /*18*/ "  max_subteam: 3",
    /*19*/ "  max_help: 2",
};

struct Edit {
  int line;          // 1-based line to replace; 0 appends, negative removes lines [-line, ...]
  std::string text;  // replacement ("" with line > 0 deletes the line)
};

struct BadTeam {
  std::string name;
  std::vector<Edit> edits;
  std::string message;  // expected part of the error message
  int line;             // expected line, 0 = any
};

std::string render(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string applyEdits(const std::vector<Edit>& edits) {
  std::vector<std::string> lines = kBaseTeam;
  std::vector<bool> removed(lines.size(), false);
  std::vector<std::string> appended;
  for (const auto& e : edits) {
    if (e.line > 0)
      lines[static_cast<std::size_t>(e.line - 1)] = e.text;
    else if (e.line < 0)
      removed[static_cast<std::size_t>(-e.line - 1)] = true;
    else
      appended.push_back(e.text);
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (!removed[i]) out.push_back(lines[i]);
  out.insert(out.end(), appended.begin(), appended.end());
  return render(out);
}

const std::vector<BadTeam>& badTeams() {
  static const std::vector<BadTeam> cases = {
      {"YamlSyntax", {{11, "  - {name: ps1, kind: perceptual"}}, "YAML syntax error", 0},
      {"UnknownTopKey", {{0, "robotz: []"}}, "unknown key 'robotz'", 20},
      {"DuplicateTopKey", {{0, "name: again"}}, "key 'name' appears twice", 20},
      {"TwoDocuments", {{0, "---"}, {0, "name: other"}}, "a second YAML document starts here", 20},
      {"UnknownSensorKey", {{3, "  gps: {cost: 2.0, price: 3}"}}, "unknown key 'price'", 3},
      {"NegativeSensorCost", {{3, "  gps: {cost: -1}"}}, "cost must be >= 0, got -1", 3},
      {"NonNumericCost", {{3, "  gps: {cost: cheap}"}}, "must be a number, got 'cheap'", 3},
      {"InfiniteCost", {{3, "  gps: {cost: .inf}"}}, "must be finite, got '.inf'", 3},
      {"BadSensorName", {{3, "  g ps: {cost: 2}"}}, "sensor name 'g ps' must be non-empty", 3},
      {"DuplicateSensor", {{4, "  gps: {cost: 1}"}}, "key 'gps' appears twice", 4},
      {"BadAbout", {{8, "  f2: {about: others}"}}, "about must be 'self' or 'other', got 'others'", 8},
      {"UnknownTypeKey", {{8, "  f2: {about: other, kind: x}"}}, "unknown key 'kind'", 8},
      {"DuplicateType", {{9, "  f2: {about: other}"}}, "key 'f2' appears twice", 9},
      {"MissingInfoTypes", {{-6, ""}, {-7, ""}, {-8, ""}, {-9, ""}}, "missing 'info_types'", 0},
      {"UndeclaredInputType",
       {{12, "  - {name: ps3, kind: perceptual, inputs: [f1, f9], output: f2, cost: 1.0}"}},
       "input 'f9' is not a declared information type",
       12},
      {"UndeclaredOutputType",
       {{11, "  - {name: ps1, kind: perceptual, output: f7, cost: 1.0}"}},
       "output 'f7' is not a declared information type",
       11},
      {"UndeclaredSchemaSensor",
       {{11, "  - {name: ps1, kind: perceptual, sensors: [lidar], output: f1, cost: 1.0}"}},
       "sensor 'lidar' is not declared",
       11},
      {"SchemaSensorTwice",
       {{11, "  - {name: ps1, kind: perceptual, sensors: [gps, gps], output: f1, cost: 1}"}},
       "sensor 'gps' is listed twice",
       11},
      {"BadKind", {{11, "  - {name: ps1, kind: perceptive, output: f1, cost: 1.0}"}}, "kind must be one of", 11},
      {"MissingKind", {{11, "  - {name: ps1, output: f1, cost: 1.0}"}}, "missing 'kind'", 11},
      {"CommunicationWithInputs",
       {{13, "  - {name: cs, kind: communication, inputs: [f1], send: f2, receive: f1, cost: 0.5}"}},
       "not 'inputs'",
       13},
      {"CommunicationWithOutput",
       {{13, "  - {name: cs, kind: communication, send: f2, receive: f1, output: f1, cost: 0.5}"}},
       "not 'output'",
       13},
      {"CommunicationWithoutReceive",
       {{13, "  - {name: cs, kind: communication, send: f2, cost: 0.5}"}},
       "needs 'receive'",
       13},
      {"CommunicationWithoutSend",
       {{13, "  - {name: cs, kind: communication, receive: f1, cost: 0.5}"}},
       "needs 'send'",
       13},
      {"UndeclaredSendType",
       {{13, "  - {name: cs, kind: communication, send: fx, receive: f1, cost: 0.5}"}},
       "send type 'fx' is not a declared information type",
       13},
      {"PlainSchemaWithSend",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, send: f1, cost: 1.0}"}},
       "only communication schemas have 'send'",
       11},
      {"MissingOutput", {{11, "  - {name: ps1, kind: perceptual, inputs: [], cost: 1.0}"}}, "missing 'output'", 11},
      {"DuplicateInput",
       {{12, "  - {name: ps3, kind: perceptual, inputs: [f1, f1], output: f2, cost: 1.0}"}},
       "input 'f1' is listed twice",
       12},
      {"NegativeSchemaCost",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: -0.5}"}},
       "cost must be >= 0, got -0.5",
       11},
      {"MissingSchemaCost", {{11, "  - {name: ps1, kind: perceptual, output: f1}"}}, "missing 'cost'", 11},
      {"NaNSchemaCost", {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: .nan}"}}, "must be finite", 11},
      {"SuccessZero",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: 1, success: 0}"}},
       "success must be in (0, 1], got 0",
       11},
      {"SuccessAboveOne",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: 1, success: 1.2}"}},
       "success must be in (0, 1], got 1.2",
       11},
      {"UnknownSchemaKey",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: 1, sucess: 0.9}"}},
       "unknown key 'sucess'",
       11},
      {"DuplicateSchemaName",
       {{12, "  - {name: ps1, kind: perceptual, output: f2, cost: 1.0}"}},
       "schema 'ps1' is declared twice",
       12},
      {"BadSchemaName",
       {{11, "  - {name: \"ps 1\", kind: perceptual, output: f1, cost: 1}"}},
       "schema name 'ps 1' must be non-empty",
       11},
      {"EmptySchemaName",
       {{11, "  - {name: \"\", kind: perceptual, output: f1, cost: 1}"}},
       "schema name '' must be non-empty",
       11},
      {"SchemasNotAList", {{10, "schemas: {a: 1}"}, {-11, ""}, {-12, ""}, {-13, ""}}, "schemas must be a list", 10},
      {"MissingRobotId", {{15, "  - {sensors: [comm]}"}}, "missing 'id'", 15},
      {"DuplicateRobot", {{16, "  - {id: r1, sensors: [gps, comm]}"}}, "robot 'r1' is declared twice", 16},
      {"UndeclaredRobotSensor", {{15, "  - {id: r1, sensors: [radar]}"}}, "sensor 'radar' is not declared", 15},
      {"RobotSensorTwice", {{15, "  - {id: r1, sensors: [comm, comm]}"}}, "sensor 'comm' is listed twice", 15},
      {"UnknownRobotKey", {{15, "  - {id: r1, sensor: [comm]}"}}, "unknown key 'sensor'", 15},
      {"SharedTypeLabelDifferentSensors",
       {{15, "  - {id: r1, sensors: [comm], type: t2}"}},
       "type 't2' with sensors [gps, comm], but robot 'r1' (line 15) of that type has sensors [comm]",
       16},
      {"LabelCollidesWithCanonicalType",
       {{16, "  - {id: r2, sensors: [gps, comm], type: comm}"}},
       "type 'comm' with sensors [gps, comm]",
       16},
      {"NoRobots", {{14, "robots: []"}, {-15, ""}, {-16, ""}}, "'robots' is empty", 14},
      {"MissingRobots", {{-14, ""}, {-15, ""}, {-16, ""}}, "missing 'robots'", 0},
      {"LimitZero", {{18, "  max_subteam: 0"}}, "max_subteam must be an integer >= 1, got 0", 18},
      {"LimitFraction", {{19, "  max_help: 1.5"}}, "must be an integer, got '1.5'", 19},
      {"UnknownLimitKey", {{19, "  max_helpers: 2"}}, "unknown key 'max_helpers'", 19},
      // Quoted, a number is a string (as in JSON): it was read as the number silently.
      {"QuotedCost",
       {{11, "  - {name: ps1, kind: perceptual, output: f1, cost: \"1.0\"}"}},
       "cost must be a number, got the quoted string \"1.0\"",
       11},
      {"NotUtf8", {{8, "  f2: {about: other, doc: a teammate\xe2\x80 position}"}}, "not UTF-8 (byte ", 8},
      {"QuotedLimit", {{18, "  max_subteam: '2'"}}, "must be an integer, got the quoted string \"2\"", 18},
  };
  return cases;
}

class BadTeamFile : public ::testing::TestWithParam<BadTeam> {};

TEST_P(BadTeamFile, LibraryReportsFileLineAndValue) {
  const BadTeam& c = GetParam();
  const std::string text = applyEdits(c.edits);
  try {
    (void)parseTeamText(text, "team.yaml");
    FAIL() << "accepted:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "team.yaml");
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << e.what();
    }
  }
}

TEST_P(BadTeamFile, CliExitsTwoAndWritesNothing) {
  const BadTeam& c = GetParam();
  test::TempDir dir;
  const auto team = dir.write("team.yaml", applyEdits(c.edits));
  const auto task = dir.write("task.yaml", "requires: [f1]\n");
  const auto sol = dir.write("sol.json", R"({"format": "sbcorla-solution/1", "nodes": [], "edges": []})");
  const auto dot = dir.path() / "sol.dot";
  const auto r = test::runCli(
      {"check", "--team", team.string(), "--task", task.string(), "--solution", sol.string(), "--dot", dot.string()});
  EXPECT_EQ(r.exitCode, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(team.string() + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  if (c.line > 0) {
    EXPECT_NE(r.err.find(fmt::format("{}:{}:", team.string(), c.line)), std::string::npos) << r.err;
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dot));
}

INSTANTIATE_TEST_SUITE_P(Rules, BadTeamFile, ::testing::ValuesIn(badTeams()),
                         [](const auto& p) { return p.param.name; });

TEST(ProblemReader, BaseTeamIsValid) {
  const auto parsed = parseTeamText(render(kBaseTeam), "team.yaml");
  const Team& t = parsed.team;
  EXPECT_EQ(t.name(), "base");
  ASSERT_EQ(t.robotCount(), 2u);
  EXPECT_EQ(t.robot(0).type, "comm");
  EXPECT_EQ(t.robot(1).type, "t2");
  EXPECT_EQ(t.limits().maxSubteam, 3);
  EXPECT_EQ(t.limits().maxHelp, 2);
  EXPECT_EQ(t.infoType(*t.findInfoType("f2")).about, Subject::Other);
  EXPECT_DOUBLE_EQ(t.schema(*t.findSchema("ps3")).success, 1.0);  // default
  EXPECT_DOUBLE_EQ(t.sensor(*t.findSensor("comm")).cost, 0.0);    // default
  // r1 (comm only) has the communication schema; ps1 needs gps, ps3 a camera.
  ASSERT_EQ(t.schemasOf(0).size(), 1u);
  EXPECT_EQ(t.schema(t.schemasOf(0)[0]).name, "cs");
  EXPECT_TRUE(t.hasSchema(1, *t.findSchema("ps1")));
  EXPECT_FALSE(t.hasSchema(1, *t.findSchema("ps3")));
  EXPECT_FALSE(parsed.task.has_value());
}

TEST(ProblemReader, PlainStringTypeIsAboutSelfWithDoc) {
  auto lines = kBaseTeam;
  lines[6] = "  f1: own global position";
  const auto t = parseTeamText(render(lines), "team.yaml").team;
  const auto& f1 = t.infoType(*t.findInfoType("f1"));
  EXPECT_EQ(f1.about, Subject::Self);
  EXPECT_EQ(f1.doc, "own global position");
}

TEST(ProblemReader, SpecExampleParses) {
  const auto ex = test::specExample();
  const auto parsed = parseTeamText(ex.team, "team.yaml");
  const Team& t = parsed.team;
  EXPECT_EQ(t.name(), "spec-example");
  ASSERT_EQ(t.robotCount(), 3u);
  EXPECT_EQ(t.robot(0).type, "comm");
  EXPECT_EQ(t.robot(1).type, "comm+gps");
  EXPECT_EQ(t.robot(2).type, "4");
  EXPECT_EQ(t.schemasOf(2).size(), 6u);  // all but ps1_gps
  const Task task = parseTaskText(ex.task, "task.yaml", t);
  EXPECT_EQ(task.name, "localize");
  ASSERT_EQ(task.required.size(), 1u);
  EXPECT_EQ(t.infoType(task.required[0]).name, "f1");
}

TEST(ProblemReader, CombinedFileHoldsTeamAndTask) {
  std::string text = "team:\n";
  for (const auto& l : kBaseTeam) text += "  " + l + "\n";
  text += "task:\n  name: go\n  requires: [f1, f2]\n";
  const auto parsed = parseTeamText(text, "both.yaml");
  ASSERT_TRUE(parsed.task.has_value());
  EXPECT_EQ(parsed.task->required.size(), 2u);
  test::TempDir dir;
  const auto file = dir.write("both.yaml", text);
  const Problem p = readProblem(file, std::nullopt);
  EXPECT_EQ(p.task.name, "go");
  // A task file on top of a combined file is ambiguous.
  const auto task = dir.write("task.yaml", "requires: [f1]\n");
  EXPECT_THROW(readProblem(file, task), InputError);
  // A combined file may hold nothing else.
  EXPECT_THROW(parseTeamText(text + "extra: 1\n", "both.yaml"), InputError);
}

TEST(ProblemReader, TeamWithoutTaskNeedsATaskFile) {
  test::TempDir dir;
  const auto team = dir.write("team.yaml", render(kBaseTeam));
  try {
    (void)readProblem(team, std::nullopt);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no task"), std::string::npos);
  }
}

// Texts are read by the files' rules: a combined text, a team and a task text, each error
// naming its source.
TEST(ProblemReader, ProblemFromTextsFollowsTheFilesRules) {
  std::string combined = "team:\n";
  for (const auto& l : kBaseTeam) combined += "  " + l + "\n";
  combined += "task:\n  name: go\n  requires: [f1]\n";
  EXPECT_EQ(parseProblemText(combined, "<team>", std::nullopt, "<task>").task.name, "go");
  const std::string team = render(kBaseTeam);
  const Problem p = parseProblemText(team, "<team>", "name: t\nrequires: [f1]\n", "<task>");
  EXPECT_EQ(p.task.name, "t");
  test::TempDir dir;
  const Problem fromFiles =
      readProblem(dir.write("team.yaml", team), dir.write("task.yaml", "name: t\nrequires: [f1]\n"));
  EXPECT_EQ(p.team.robotCount(), fromFiles.team.robotCount());
  EXPECT_EQ(p.task.required, fromFiles.task.required);
  const auto message = [&](const std::string& teamText, const std::optional<std::string>& taskText) {
    try {
      (void)parseProblemText(teamText, "<team>", taskText, "<task>");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(team, std::nullopt), "<team>: no task: give a task file, or a file holding both team: and task:");
  EXPECT_EQ(message(combined, "requires: [f1]\n").rfind("<team>: this file already holds a task", 0), 0u);
  EXPECT_EQ(message(team, "name: t\nrequires: [f9]\n").rfind("<task>:2:", 0), 0u);
}

struct BadTask {
  std::string name, text, message;
  int line;
};

class BadTaskFile : public ::testing::TestWithParam<BadTask> {};

TEST_P(BadTaskFile, ReportsFileLineAndValue) {
  const auto& c = GetParam();
  const Team team = parseTeamText(render(kBaseTeam), "team.yaml").team;
  try {
    (void)parseTaskText(c.text, "task.yaml", team);
    FAIL() << "accepted: " << c.text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << e.what();
    }
  }
  test::TempDir dir;
  const auto teamFile = dir.write("team.yaml", render(kBaseTeam));
  const auto taskFile = dir.write("task.yaml", c.text);
  const auto sol = dir.write("sol.json", R"({"format": "sbcorla-solution/1", "nodes": [], "edges": []})");
  const auto r =
      test::runCli({"check", "--team", teamFile.string(), "--task", taskFile.string(), "--solution", sol.string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find(taskFile.string() + ":"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BadTaskFile,
    ::testing::Values(BadTask{"EmptyRequires", "name: t\nrequires: []\n", "must name at least one information type", 2},
                      BadTask{"UndeclaredType", "requires: [f1, f9]\n", "required type 'f9' is not a declared", 1},
                      BadTask{"TypeTwice", "requires: [f1, f1]\n", "required type 'f1' is listed twice", 1},
                      BadTask{"UnknownKey", "name: t\nrequire: [f1]\n", "unknown key 'require'", 2},
                      BadTask{"MissingRequires", "name: t\n", "missing 'requires'", 1},
                      BadTask{"RequiresNotAList", "requires: f1\n", "task requires must be a list", 1},
                      BadTask{"EmptyFile", "", "file is empty", 0}),
    [](const auto& p) { return p.param.name; });

TEST(ProblemReader, TopLevelMustBeAMap) {
  EXPECT_THROW(parseTeamText("- a\n- b\n", "team.yaml"), InputError);
  EXPECT_THROW(parseTeamText("just text\n", "team.yaml"), InputError);
  EXPECT_THROW(parseTeamText("", "team.yaml"), InputError);
}

TEST(ProblemReader, FuzzFindingsAreInputErrorsNotHangs) {
  // yaml-cpp 0.7's LoadAll looped forever on these (found by fuzz/fuzz_problem_reader).
  for (const char* text : {"!nAz:,", "!a,", "!:,", ",", "[:", "{:"}) {
    EXPECT_THROW(parseTeamText(text, "team.yaml"), InputError) << text;
  }
  // Document markers: a leading '---' is fine, a second document is not.
  EXPECT_NO_THROW(parseTeamText("---\n" + render(kBaseTeam), "team.yaml"));
  EXPECT_NO_THROW(parseTeamText("%YAML 1.2\n---\n" + render(kBaseTeam) + "...\n", "team.yaml"));
  EXPECT_THROW(parseTeamText(render(kBaseTeam) + "...\nname: x\n", "team.yaml"), InputError);
}

TEST(ProblemReader, MissingFileIsAnInputError) {
  EXPECT_THROW(readTeamFile("/nonexistent/team.yaml"), InputError);
  const auto r = test::runCli({"check", "--team", "/nonexistent/team.yaml", "--solution", "/nonexistent/s.json"});
  EXPECT_EQ(r.exitCode, 2);
}

}  // namespace
}  // namespace sbcorla
