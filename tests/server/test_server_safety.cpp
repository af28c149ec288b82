// The planning server's safety: loopback by default, the bearer token, body limits, and a
// JSON 4xx naming the field (and the line) for every malformed request, never a crash.

#include <string>

#include <gtest/gtest.h>

#include "server/server_fixture.hpp"

namespace sbcorla::test {
namespace {

using server::ServerOptions;

TEST(ServerOptions, AnotherAddressThanLoopbackNeedsAToken) {
  ServerOptions o;
  o.host = "0.0.0.0";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.token = "a-token-of-enough-length";
  EXPECT_NO_THROW(o.validate());
  o.host = "127.0.0.1";
  o.token.clear();
  EXPECT_NO_THROW(o.validate());
  o.maxJobs = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.maxJobs = 1;
  o.defaultTimeLimit = 700;  // above maxTimeLimit
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.defaultTimeLimit = 10;
  o.repositories = {{"a", "x.db"}, {"a", "y.db"}};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(ServerOptions, LoopbackAndTokenComparison) {
  EXPECT_TRUE(server::isLoopback("127.0.0.1"));
  EXPECT_TRUE(server::isLoopback("::1"));
  EXPECT_TRUE(server::isLoopback("localhost"));
  EXPECT_FALSE(server::isLoopback("0.0.0.0"));
  EXPECT_FALSE(server::isLoopback("192.168.1.4"));
  EXPECT_TRUE(server::constantTimeEqual("Bearer abc", "Bearer abc"));
  EXPECT_FALSE(server::constantTimeEqual("Bearer abc", "Bearer abd"));
  EXPECT_FALSE(server::constantTimeEqual("Bearer ab", "Bearer abc"));
  EXPECT_FALSE(server::constantTimeEqual("", "x"));
}

TEST(ServerSafety, ATokenGuardsTheApiButNotThePage) {
  ServerOptions o;
  o.token = "s3cret-token-0123456789";
  RunningServer s(o);
  auto anonymous = s.client();
  const auto refused = anonymous->Get("/api/health");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 401);
  EXPECT_EQ(bodyOf(refused)["field"], "Authorization");
  auto wrong = s.client("s3cret-token-0123456780");
  EXPECT_EQ(wrong->Get("/api/health")->status, 401);
  auto right = s.client(o.token);
  EXPECT_EQ(right->Get("/api/health")->status, 200);
  EXPECT_EQ(anonymous->Get("/")->status, 200);  // the page, which then asks for the token
}

TEST(ServerSafety, BodiesOverTheLimitGet413) {
  ServerOptions o;
  o.maxBodyBytes = 1000;
  RunningServer s(o);
  auto c = s.client();
  const auto res = c->Post("/api/problems", std::string(5000, 'x'), "application/yaml");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  EXPECT_TRUE(bodyOf(res).contains("error"));
  EXPECT_EQ(c->Get("/api/health")->status, 200);  // and the server goes on
}

struct BadRequest {
  std::string name, path, body;
  int status;
  std::string field;  // "" when the error names none
  int line = 0;       // 0 when the error names none
};

/// Its name in test listings (ctest shows the parameter), not its bytes.
void PrintTo(const BadRequest& b, std::ostream* os) { *os << b.name; }

class MalformedRequests : public testing::TestWithParam<BadRequest> {};

TEST_P(MalformedRequests, GetA4xxWithAJsonErrorNamingTheField) {
  static RunningServer s;
  auto c = s.client();
  static const nlohmann::json problem = bodyOf(postJson(*c, "/api/problems", dissertationTexts()));
  ASSERT_EQ(problem.value("id", ""), "p1");  // the requests below name it
  const BadRequest& b = GetParam();
  const auto res = c->Post(b.path.c_str(), b.body, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, b.status) << res->body;
  const nlohmann::json j = bodyOf(res);
  ASSERT_TRUE(j.contains("error")) << res->body;
  EXPECT_EQ(j.value("field", ""), b.field) << res->body;
  if (b.line) {
    EXPECT_EQ(j.value("line", 0), b.line) << res->body;
  }
  EXPECT_EQ(c->Get("/api/health")->status, 200);
}

const std::string kTeam = "team:\n  sensors: {gps: {cost: 2.0}, comm: {}}\n  info_types: {f1: {about: self}}\n";

INSTANTIATE_TEST_SUITE_P(
    Server, MalformedRequests,
    testing::Values(
        BadRequest{"not_json", "/api/jobs", "{\"problem\": \n\"p1\",", 400, "", 2},
        BadRequest{"not_an_object", "/api/jobs", "[1,2]", 400, ""},
        BadRequest{"unknown_field", "/api/jobs", R"({"problem":"p1","colour":"red"})", 400, "colour"},
        BadRequest{"no_problem", "/api/jobs", R"({"algorithm":"ca"})", 400, "problem"},
        BadRequest{"unknown_problem", "/api/jobs", R"({"problem":"p999"})", 404, "problem"},
        BadRequest{"limit_kind", "/api/jobs", R"({"problem":"p1","time_limit":"ten"})", 400, "time_limit"},
        BadRequest{"limit_range", "/api/jobs", R"({"problem":"p1","time_limit":1e9})", 400, "time_limit"},
        BadRequest{"inline_team_kind", "/api/jobs", R"({"problem":{"team":5}})", 400, "problem.team"},
        BadRequest{"inline_yaml_line", "/api/jobs",
                   nlohmann::json{{"problem", {{"team", kTeam + "  schemas: [\n"}}}}.dump(), 400, "problem.team", 5},
        BadRequest{"inline_unknown_key", "/api/jobs", R"({"problem":{"team":"x","tusk":"y"}})", 400, "problem.tusk"},
        BadRequest{"yaml_rule", "/api/problems", "team:\n  sensors: {gps: {cost: -1}}\n", 400, "body", 2},
        BadRequest{"empty_problem", "/api/problems", "", 400, ""},
        BadRequest{"not_utf8", "/api/problems", "team:\n  sensors: {g\xffs: {}}\n", 400, "", 2},
        BadRequest{"too_deep", "/api/jobs", std::string(100000, '[') + std::string(100000, ']'), 400, "", 1},
        BadRequest{"key_twice", "/api/jobs", "{\"problem\": \"p1\",\n\"algorithm\": \"ca\", \"algorithm\": \"el\"}",
                   400, "", 2},
        BadRequest{"texts_key_twice", "/api/problems", "{\"team\": \"x\",\n\"team\": \"y\"}", 400, "", 2},
        BadRequest{"generate_app", "/api/problems/generate", R"({"application":"Z","robots":5})", 400, "application"},
        BadRequest{"generate_size", "/api/problems/generate", R"({"application":"D","robots":2})", 400, "robots"},
        BadRequest{"generate_huge", "/api/problems/generate", R"({"application":"A","robots":18446744073709551615})",
                   400, "robots"},
        BadRequest{"check_no_solution", "/api/check", R"({"problem":"p1"})", 400, "solution"},
        BadRequest{"session_params", "/api/sessions", R"({"problem":"p1","parameters":{"repair_seconds":-1}})", 400,
                   "parameters"},
        BadRequest{"session_unknown", "/api/sessions/s99/events", R"({"event":"leave","robot":"r1"})", 404, "id"},
        BadRequest{"no_repository", "/api/jobs", R"({"problem":"p1","repository":"fleet"})", 404, "repository"},
        BadRequest{"harvest_unknown_repo", "/api/repositories/fleet/harvest", "{}", 404, "name"}),
    [](const testing::TestParamInfo<BadRequest>& param) { return param.param.name; });

TEST(ServerSafety, UnknownEndpointsAndAssetsAreJson404s) {
  RunningServer s;
  auto c = s.client();
  for (const char* path : {"/api/nothing", "/assets/..%2Fsecret", "/assets/.hidden", "/api/jobs/j77"}) {
    const auto res = c->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 404) << path;
    EXPECT_TRUE(bodyOf(res).contains("error")) << path;
  }
}

TEST(ServerSafety, InvalidUtf8EventsAreRefusedAndTheSessionGoesOn) {
  RunningServer s;
  auto c = s.client();
  const std::string problem = bodyOf(postJson(*c, "/api/problems", dissertationTexts()))["id"];
  const auto opened = postJson(*c, "/api/sessions", {{"problem", problem}, {"improve_seconds", 0}});
  ASSERT_EQ(opened->status, 201) << opened->body;
  const std::string id = bodyOf(opened)["id"];
  const auto bad = c->Post(("/api/sessions/" + id + "/events").c_str(), "{\"event\":\"leave\",\"robot\":\"r\xff\"}",
                           "application/json");
  EXPECT_EQ(bad->status, 400);
  const auto good = postJson(*c, "/api/sessions/" + id + "/events", {{"event", "leave"}, {"robot", "r1"}});
  ASSERT_EQ(good->status, 200) << good->body;
  EXPECT_EQ(bodyOf(good)["outputs"][0]["type"], "plan");
}

}  // namespace
}  // namespace sbcorla::test
