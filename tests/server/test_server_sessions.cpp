// Online sessions, the repository endpoints and check, through the server.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "server/server_fixture.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla::test {
namespace {

std::string postedDissertation(httplib::Client& c) {
  const auto res = postJson(c, "/api/problems", dissertationTexts());
  EXPECT_EQ(res->status, 201) << res->body;
  return bodyOf(res).value("id", "");
}

TEST(ServerSessions, EventsChangeThePlanAndTheStreamHasEveryVersion) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = postedDissertation(*c);
  const auto opened = postJson(*c, "/api/sessions", {{"problem", problem}, {"improve_seconds", 0}});
  ASSERT_EQ(opened->status, 201) << opened->body;
  const nlohmann::json session = bodyOf(opened);
  const std::string id = session["id"];
  ASSERT_FALSE(session["outputs"].empty());
  EXPECT_EQ(session["outputs"][0]["type"], "plan");
  EXPECT_EQ(session["outputs"][0]["served"], 5);

  // A leave, an event that does not fit, and a join, as JSON lines in one post.
  const std::string lines =
      "{\"event\":\"leave\",\"robot\":\"r1\"}\n"
      "{\"event\":\"leave\",\"robot\":\"nobody\"}\n"
      "\n"
      "{\"event\":\"join\",\"robot\":{\"id\":\"r6\",\"sensors\":[\"gps\",\"comm\"]}}\n";
  const auto posted = c->Post(("/api/sessions/" + id + "/events").c_str(), lines, "application/x-ndjson");
  ASSERT_EQ(posted->status, 200) << posted->body;
  const nlohmann::json outputs = bodyOf(posted)["outputs"];
  ASSERT_EQ(outputs.size(), 3u) << outputs.dump();
  EXPECT_EQ(outputs[0]["type"], "plan");
  EXPECT_EQ(outputs[0]["served"], 4);
  EXPECT_EQ(outputs[1]["type"], "error");
  EXPECT_EQ(outputs[1]["line"], 2);  // the session counts the lines it was given
  EXPECT_EQ(outputs[2]["type"], "plan");
  EXPECT_EQ(outputs[2]["served"], 5);
  EXPECT_EQ(outputs[2]["robots"], 5);

  // The stream replays every output, in order.
  auto other = s.client();
  const auto events = readStream(*other, "/api/sessions/" + id + "/stream",
                                 [](const std::vector<StreamedEvent>& e) { return e.size() >= 4; });
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].name, "plan");
  EXPECT_EQ(events[2].name, "error");
  EXPECT_EQ(events[3].data["version"], outputs[2]["version"]);

  const nlohmann::json described = bodyOf(c->Get(("/api/sessions/" + id).c_str()));
  EXPECT_EQ(described["events"].size(), 3u);
  EXPECT_EQ(described["version"], outputs[2]["version"]);
  EXPECT_EQ(c->Delete(("/api/sessions/" + id).c_str())->status, 200);
  EXPECT_EQ(c->Get(("/api/sessions/" + id).c_str())->status, 404);
}

TEST(ServerSessions, TheLimitOfOpenSessionsIsKept) {
  server::ServerOptions o;
  o.maxSessions = 1;
  RunningServer s(o);
  auto c = s.client();
  const std::string problem = postedDissertation(*c);
  EXPECT_EQ(postJson(*c, "/api/sessions", {{"problem", problem}, {"improve_seconds", 0}})->status, 201);
  EXPECT_EQ(postJson(*c, "/api/sessions", {{"problem", problem}, {"improve_seconds", 0}})->status, 503);
}

TEST(ServerProblems, ArePostedAsYamlAsJsonOrAsTwoTexts) {
  RunningServer s;
  auto c = s.client();
  const std::string yaml =
      "team:\n  sensors: {gps: {cost: 2.0}, comm: {}}\n  info_types: {f1: {about: self}}\n  schemas:\n"
      "    - {name: ps1_gps, kind: perceptual, sensors: [gps], inputs: [], output: f1, cost: 1.0}\n"
      "  robots:\n    - {id: r3, sensors: [gps, comm]}\ntask:\n  requires: [f1]\n";
  const nlohmann::json json = {{"team",
                                {{"sensors", {{"gps", {{"cost", 2.0}}}, {"comm", nlohmann::json::object()}}},
                                 {"info_types", {{"f1", {{"about", "self"}}}}},
                                 {"schemas",
                                  {{{"name", "ps1_gps"},
                                    {"kind", "perceptual"},
                                    {"sensors", {"gps"}},
                                    {"inputs", nlohmann::json::array()},
                                    {"output", "f1"},
                                    {"cost", 1.0}}}},
                                 {"robots", {{{"id", "r3"}, {"sensors", {"gps", "comm"}}}}}}},
                               {"task", {{"requires", {"f1"}}}}};
  for (const auto& [body, type] : {std::pair{yaml, "application/yaml"}, std::pair{json.dump(), "application/json"},
                                   std::pair{dissertationTexts().dump(), "application/json"}}) {
    const auto res = c->Post("/api/problems", body, type);
    ASSERT_EQ(res->status, 201) << res->body;
    const nlohmann::json summary = bodyOf(res);
    EXPECT_EQ(summary["requires"], nlohmann::json::array({"f1"}));
    const nlohmann::json held = bodyOf(c->Get(("/api/problems/" + summary["id"].get<std::string>()).c_str()));
    EXPECT_EQ(held["robots"], summary["robots"]);
    EXPECT_TRUE(held["team_yaml"].get<std::string>().find("ps1_gps") != std::string::npos);
  }
  EXPECT_EQ(bodyOf(c->Get("/api/problems")).size(), 3u);
}

TEST(ServerCheck, GivesTheValidatorsVerdict) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = postedDissertation(*c);
  const Problem p = dissertation();
  nlohmann::json solution = solutionToJson(p, dissertationSolution(p), "hand");
  const nlohmann::json good = bodyOf(postJson(*c, "/api/check", {{"problem", problem}, {"solution", solution}}));
  EXPECT_TRUE(good["valid"].get<bool>()) << good.dump();
  EXPECT_TRUE(good["violations"].empty());
  // Without its goal edges no robot is served, and the reported figures no longer agree.
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : solution["edges"])
    if (!e["to"].get<std::string>().starts_with("goal:")) edges.push_back(e);
  solution["edges"] = edges;
  const nlohmann::json bad = bodyOf(postJson(*c, "/api/check", {{"problem", problem}, {"solution", solution}}));
  EXPECT_FALSE(bad["valid"].get<bool>());
  ASSERT_FALSE(bad["violations"].empty());
  EXPECT_TRUE(bad["assigned"].empty());
  // A malformed file names its line.
  const auto malformed = postJson(
      *c, "/api/check", {{"problem", problem}, {"solution", "{\n\"format\": \"sbcorla-solution/1\",\n\"nodes\": [}"}});
  EXPECT_EQ(malformed->status, 400);
  EXPECT_EQ(bodyOf(malformed)["line"], 3) << malformed->body;
}

TEST(ServerRepository, HarvestListShowExport) {
  TempDir dir;
  server::ServerOptions o;
  o.repositories = {{"fleet", (dir.path() / "fleet.db").string()}};
  RunningServer s(o);
  auto c = s.client();
  EXPECT_EQ(c->Get("/api/repositories/fleet/chunks")->status, 404);  // nothing harvested yet
  const nlohmann::json before = bodyOf(c->Get("/api/repositories"));
  EXPECT_FALSE(before[0]["exists"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "fleet.db"));  // listing creates nothing

  const std::string problem = postedDissertation(*c);
  const Problem p = dissertation();
  const nlohmann::json solution = solutionToJson(p, dissertationSolution(p), "hand");
  const auto harvested =
      postJson(*c, "/api/repositories/fleet/harvest", {{"problem", problem}, {"solution", solution}});
  ASSERT_EQ(harvested->status, 200) << harvested->body;
  const nlohmann::json h = bodyOf(harvested);
  EXPECT_GT(h["chunks"]["added"].get<int>(), 0);
  // The same plan again adds nothing: identical chunks are stored once.
  const nlohmann::json again =
      bodyOf(postJson(*c, "/api/repositories/fleet/harvest", {{"problem", problem}, {"solution", solution}}));
  EXPECT_EQ(again["chunks"]["added"], 0);
  EXPECT_EQ(again["chunks"]["total"], h["chunks"]["total"]);

  const nlohmann::json list = bodyOf(c->Get("/api/repositories/fleet/chunks"));
  EXPECT_EQ(list["total"], h["chunks"]["total"]);
  EXPECT_EQ(list["chunks"].size(), list["total"].get<std::size_t>());
  const auto store = openStore((dir.path() / "fleet.db").string(), StoreAccess::ReadOnly);
  EXPECT_EQ(list["total"].get<std::size_t>(), store->chunkCount());
  const nlohmann::json shown = bodyOf(c->Get("/api/repositories/fleet/chunks/0"));
  EXPECT_EQ(shown["output"], list["chunks"][0]["output"]);
  EXPECT_EQ(c->Get("/api/repositories/fleet/chunks/999")->status, 404);
  const auto exported = c->Get("/api/repositories/fleet/export");
  ASSERT_EQ(exported->status, 200);
  EXPECT_EQ(bodyOf(exported)["chunks"].size(), list["total"].get<std::size_t>());
  EXPECT_EQ(c->Get("/api/repositories/fleet/export?format=text")->status, 200);
  EXPECT_EQ(c->Get("/api/repositories/fleet/export?format=xml")->status, 400);

  // A solution that is not valid is not harvested.
  nlohmann::json broken = solution;
  broken["edges"] = nlohmann::json::array();
  const auto refused = postJson(*c, "/api/repositories/fleet/harvest", {{"problem", problem}, {"solution", broken}});
  EXPECT_EQ(refused->status, 400);
  EXPECT_EQ(bodyOf(refused)["field"], "solution");
}

}  // namespace
}  // namespace sbcorla::test
