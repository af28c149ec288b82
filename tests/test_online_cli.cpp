// `sbcorla online`: events in as JSON lines, plans out as JSON lines, each plan valid by the
// same `check` a user would run; bad lines refused with their line number; what
// accommodation learned kept in the repository across runs.
#include <gtest/gtest.h>

#include <sstream>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/online/accommodation.hpp"
#include "sbcorla/online/evidence_store.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using test::runCli;
using test::runCliWithInput;
using test::sourceDir;
using test::TempDir;

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

std::vector<std::string> args(const std::vector<std::string>& extra) {
  const auto dir = sourceDir() / "examples" / "dissertation";
  std::vector<std::string> a{
      "online", "--team", (dir / "team.yaml").string(), "--task", (dir / "task.yaml").string(), "--improve-seconds",
      "0"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(OnlineCli, EveryPlanLineIsAValidSolutionOfTheTeamAtThatTime) {
  TempDir tmp;
  const std::string events =
      "{\"event\":\"leave\",\"robot\":\"r4\"}\n"
      "{\"event\":\"join\",\"robot\":{\"id\":\"r6\",\"sensors\":[\"gps\",\"comm\"],\"type\":\"5\"}}\n"
      "{\"event\":\"sensor_failed\",\"robot\":\"r5\",\"sensor\":\"laser\"}\n";
  const auto r = runCliWithInput(args({}), events);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 4U);
  // The team after each event, written as a file, judges the plan published for it.
  const std::vector<std::vector<std::string>> teams{{"r1", "r2", "r3", "r4", "r5"},
                                                    {"r1", "r2", "r3", "r5"},
                                                    {"r1", "r2", "r3", "r5", "r6"},
                                                    {"r1", "r2", "r3", "r5", "r6"}};
  const std::string catalog = test::readText(sourceDir() / "examples" / "dissertation" / "team.yaml");
  const std::string head = catalog.substr(0, catalog.find("robots:"));
  const std::string limits = catalog.substr(catalog.find("limits:"));
  const std::map<std::string, std::string> robot{{"r1", "  - {id: r1, sensors: [comm], type: \"6\"}\n"},
                                                 {"r2", "  - {id: r2, sensors: [comm], type: \"6\"}\n"},
                                                 {"r3", "  - {id: r3, sensors: [gps, comm], type: \"5\"}\n"},
                                                 {"r4", "  - {id: r4, sensors: [gps, comm], type: \"5\"}\n"},
                                                 {"r5", "  - {id: r5, sensors: [laser, camera, comm], type: \"4\"}\n"},
                                                 {"r6", "  - {id: r6, sensors: [gps, comm], type: \"5\"}\n"}};
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i]["type"], "plan");
    EXPECT_EQ(out[i]["version"], i + 1);
    std::string team = head + "robots:\n";
    for (const auto& id : teams[i])
      team +=
          i == 3 && id == "r5" ? "  - {id: r5, sensors: [camera, comm], type: \"4-without-laser\"}\n" : robot.at(id);
    team += limits;
    const auto teamFile = tmp.write("team" + std::to_string(i) + ".yaml", team);
    const auto solution = tmp.write("plan" + std::to_string(i) + ".json", out[i]["solution"].dump());
    const auto check =
        runCli({"check", "--team", teamFile.string(), "--task",
                (sourceDir() / "examples" / "dissertation" / "task.yaml").string(), "--solution", solution.string()});
    EXPECT_EQ(check.exitCode, 0) << "plan " << i + 1 << ": " << check.out << check.err;
    EXPECT_EQ(out[i]["robots"], teams[i].size());
  }
  EXPECT_EQ(out[1]["cause"], "leave r4");
  EXPECT_EQ(out[2]["change"]["robots"], nlohmann::json::array({"r6"}));
}

TEST(OnlineCli, BadLinesAreRefusedWithTheirLineAndTheSessionGoesOn) {
  const auto r =
      runCliWithInput(args({"--brief"}),
                      "{\"event\":\"leave\",\"robot\":\"r9\"}\nnot json\n\n{\"event\":\"leave\",\"robot\":\"r1\"}\n");
  EXPECT_EQ(r.exitCode, 2);
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 4U);
  EXPECT_EQ(out[1]["type"], "error");
  EXPECT_EQ(out[1]["line"], 1);
  EXPECT_EQ(out[1]["message"], "<stdin>:1: no robot 'r9' in the team");
  EXPECT_EQ(out[2]["line"], 2);
  EXPECT_EQ(out[3]["type"], "plan");
  EXPECT_EQ(out[3]["version"], 2);
  EXPECT_FALSE(out[3].contains("solution"));
  EXPECT_NE(r.err.find("error: <stdin>:1: no robot 'r9' in the team"), std::string::npos);
}

TEST(OnlineCli, LinesThatAreNotUtf8OrNestTooDeepAreRefusedAndTheSessionGoesOn) {
  // A robot id with the byte 0xff ended the session with a nlohmann type_error (exit 4).
  const auto r =
      runCliWithInput(args({"--brief"}), "{\"event\":\"leave\",\"robot\":\"r\xff\"}\n" + std::string(100000, '[') +
                                             "\n{\"event\":\"leave\",\"robot\":\"r1\"}\n");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 4U) << r.out;
  EXPECT_EQ(out[1]["type"], "error");
  EXPECT_EQ(out[1]["line"], 1);
  EXPECT_NE(out[1]["message"].get<std::string>().find("not UTF-8"), std::string::npos);
  EXPECT_EQ(out[2]["type"], "error");
  EXPECT_EQ(out[2]["line"], 2);
  EXPECT_NE(out[2]["message"].get<std::string>().find("nested deeper"), std::string::npos);
  EXPECT_EQ(out[3]["type"], "plan");
  EXPECT_EQ(out[3]["cause"], "leave r1");
}

TEST(OnlineCli, ALineThatRepeatsAKeyIsRefusedAndTheSessionGoesOn) {
  // The parser kept the last robot, so the user's line meant what it said second.
  const auto r = runCliWithInput(args({"--brief"}),
                                 "{\"event\":\"leave\",\"robot\":\"r1\",\"robot\":\"r2\"}\n"
                                 "{\"event\":\"leave\",\"robot\":\"r1\"}\n");
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 3U) << r.out;
  EXPECT_EQ(out[1]["type"], "error");
  EXPECT_EQ(out[1]["line"], 1);
  EXPECT_NE(out[1]["message"].get<std::string>().find("the key \"robot\" appears twice"), std::string::npos) << out[1];
  EXPECT_EQ(out[2]["type"], "plan");
  EXPECT_EQ(out[2]["cause"], "leave r1");
}

TEST(OnlineCli, WhatAccommodationLearnedSurvivesARestartThroughTheRepository) {
  TempDir tmp;
  const auto repo = (tmp.path() / "r.db").string();
  std::string events;
  for (int i = 0; i < 5; ++i)
    events += "{\"event\":\"outcomes\",\"outcomes\":[{\"robot\":\"r3\",\"schema\":\"ps1_gps\",\"ok\":false}]}\n";
  ASSERT_EQ(runCliWithInput(args({"--brief", "--repo", repo}), events).exitCode, 0);
  ASSERT_EQ(runCliWithInput(args({"--brief", "--repo", repo}), events).exitCode, 0);
  Accommodation loaded;
  loadEvidence(*openStore(repo, StoreAccess::ReadOnly), loaded);
  ASSERT_EQ(loaded.evidence().size(), 1U);
  const auto& [key, e] = *loaded.evidence().begin();
  EXPECT_EQ(key, (Accommodation::Key{"ps1_gps", "5", "r3"}));
  EXPECT_EQ(e.trials, 10U);
  EXPECT_EQ(e.successes, 0U);
  // A third session starts from it: under min_success 0.9 r3 no longer plans with its GPS.
  const auto r = runCliWithInput(args({"--repo", repo, "--min-success", "0.9"}), "");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto out = lines(r.out);
  ASSERT_GE(out.size(), 2U);
  EXPECT_EQ(out[1]["cause"], "evidence from " + repo);
  for (const auto& n : out[1]["solution"]["nodes"])
    EXPECT_FALSE(n["robot"] == "r3" && n["schema"] == "ps1_gps") << n.dump();
  // The chunks' records too: r3's flow is its GPS alone (the first plan), so each of the ten
  // events is one failed trial of that chunk; r4's flow (the same chunk) got no outcome.
  const auto chunks = openStore(repo, StoreAccess::ReadOnly);
  std::int64_t trials = 0, successes = 0;
  for (const StoredChunk& c : chunks->queryStored()) {
    trials += c.usage.trials;
    successes += c.usage.successes;
  }
  EXPECT_EQ(trials, 10);
  EXPECT_EQ(successes, 0);
  EXPECT_EQ(chunks->records().size(), 1U);
}

TEST(OnlineCli, ForgettingIsCheckedWithAPreciseMessage) {
  const auto r = runCliWithInput(args({"--forgetting", "1.3"}), "");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("forgetting must be in (0, 1], got 1.3"), std::string::npos) << r.err;
  EXPECT_EQ(runCliWithInput(args({"--brief", "--forgetting", "0.5"}), "").exitCode, 0);
}

}  // namespace
}  // namespace sbcorla
