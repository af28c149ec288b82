// The service layer: a solve request does what `sbcorla solve` does around the search (its
// checks before any work, the validation after it, the statistics), the online driver turns
// events into plans that each pass the validator, and the chunk exchange format reads back
// what it writes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <vector>

#include "sbcorla/chunks/chunk_json.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/service/chunk_exchange.hpp"
#include "sbcorla/service/online_driver.hpp"
#include "sbcorla/service/solve_request.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using test::dissertation;
using ::testing::HasSubstr;

service::SolveRequest request(const Problem& p, const std::string& algo, nlohmann::json params = {}) {
  service::SolveRequest r;
  r.problem = p;
  r.algorithm = algo;
  r.parameters = params.is_null() ? nlohmann::json::object() : std::move(params);
  r.timeLimitSeconds = 30;
  return r;
}

TEST(SolveRequest, GivesWhatTheSolverGivesForTheSameSeedValidatedWithItsStatus) {
  const Problem p = generateApplication(Application::A, 8, 3);
  const service::SolveOutcome out = service::solve(request(p, "ra", {{"seed", 5}, {"trials", 50}}));
  const SolveResult direct = makeSolver("ra", {{"seed", 5}, {"trials", 50}})->solve(p, Termination{});
  EXPECT_EQ(solutionToJson(p, out.result.solution, "ra"), solutionToJson(p, direct.solution, "ra"));
  EXPECT_TRUE(validate(p, out.result.solution).valid());
  EXPECT_EQ(out.stats["status"], std::string(statusName(out.result.status)));
  EXPECT_EQ(out.stats["iterations"], 50);
  EXPECT_THAT(out.summary, HasSubstr("50 orderings"));
}

TEST(SolveRequest, RefusesWhatCannotRunBeforeAnyWork) {
  const Problem p = dissertation();
  EXPECT_THROW(service::SolveJob(request(p, "simplex")), service::RequestError);
  try {
    service::SolveJob job(request(p, "ra", {{"unserved_first", 1.5}}));
    FAIL() << "an out-of-range parameter ran";
  } catch (const service::RequestError& e) {
    EXPECT_THAT(e.what(), HasSubstr("1.5"));
  }
  EXPECT_THROW(service::SolveJob(request(p, "ca", {{"seed", 1}})), service::RequestError) << "ca takes no seed";
  EXPECT_THROW(service::SolveJob(request(p, "eca")), service::RequestError) << "eca needs a repository";
  service::SolveRequest missing = request(p, "eca");
  missing.repository = (test::TempDir().path() / "none.db").string();
  try {
    service::SolveJob job(std::move(missing));
    FAIL() << "a missing repository was accepted";
  } catch (const service::RequestError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no such repository"));
  }
  service::SolveRequest startless = request(p, "ca");
  startless.startFile = (test::sourceDir() / "examples" / "dissertation" / "solution.json").string();
  EXPECT_THROW(service::SolveJob(std::move(startless)), service::RequestError) << "ca takes no start";
}

TEST(SolveRequest, AnOptionalRepositoryThatIsMissingIsAWarningNotAnError) {
  const test::TempDir dir;
  service::SolveRequest r = request(dissertation(), "eca2");
  r.repository = (dir.path() / "none.db").string();
  service::SolveJob job(std::move(r));
  ASSERT_EQ(job.warnings().size(), 1U);
  EXPECT_THAT(job.warnings()[0], HasSubstr("runs without chunks"));
  const service::SolveOutcome out = job.run();
  EXPECT_TRUE(validate(job.request().problem, out.result.solution).valid());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "none.db")) << "a read never creates a repository";
}

TEST(SolveRequest, AStartThatIsNotASolutionOfTheProblemIsBadInputNamingTheFile) {
  const test::TempDir dir;
  // The dissertation's solution with one of its robots renamed to one the team does not have.
  std::string text = test::readText(test::sourceDir() / "examples" / "dissertation" / "solution.json");
  const auto at = text.find("\"r3\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 4, "\"nobody\"");
  const auto file = dir.write("start.json", text);
  service::SolveRequest r = request(dissertation(), "exact");
  r.startFile = file.string();
  try {
    service::SolveJob job(std::move(r));
    FAIL() << "a start naming an unknown robot was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr("--start must be a solution of this problem"));
  }
}

TEST(SolveRequest, ACancelledRequestEndsWithItsBestValidSolution) {
  const Problem p = generateApplication(Application::B, 30, 2);
  std::atomic<bool> cancel{false};
  service::SolveRequest r = request(p, "ra", {{"trials", 1000000}});
  r.cancel = {&cancel};
  r.progress = [&](const ProgressEvent& e) {
    if (e.improved) cancel.store(true);  // at the first solution
  };
  const service::SolveOutcome out = service::solve(std::move(r));
  EXPECT_EQ(out.result.stats.stoppedBy, StopReason::Cancelled);
  EXPECT_FALSE(out.result.figures.assigned.empty());
  EXPECT_LT(out.result.stats.iterations, 1000000U);
  EXPECT_TRUE(validate(p, out.result.solution).valid());
}

TEST(SolveRequest, ACancelledRunDoesNotHarvestItsPlanToCountChunkUses) {
  // Counting uses harvests the whole plan (0.2 s at 10,000 robots): a cancelled run, which
  // must end at once, says it did not count them; a run that ends by itself counts them.
  const Problem p = generateApplication(Application::A, 8, 2);
  const test::TempDir dir;
  const std::string repo = (dir.path() / "chunks.db").string();
  CaParams one;
  one.trials = 1;
  openStore(repo)->storeChunks(harvestChunks(p, CaSolver(one).solve(p, Termination{}).solution));
  for (const bool cancelIt : {true, false}) {
    std::atomic<bool> cancel{cancelIt};
    service::SolveRequest r = request(p, "eca");
    r.repository = repo;
    r.cancel = {&cancel};
    const service::SolveOutcome out = service::solve(std::move(r));
    const auto& use = out.stats.at("chunk_use");
    if (cancelIt) {
      EXPECT_EQ(use.at("recorded"), false) << use.dump();
      EXPECT_THAT(use.value("why", ""), HasSubstr("cancelled"));
    } else {
      EXPECT_TRUE(use.at("recorded").is_number()) << use.dump();
    }
  }
}

TEST(SolveRequest, SaysWhichRobotsAreLeftAndWhy) {
  const Problem p = generateApplication(Application::B, 10, 1);
  service::SolveRequest r = request(p, "ca", {{"trials", 1}});
  r.timeLimitSeconds = 0;  // stopped before serving anyone
  const service::SolveOutcome out = service::solve(std::move(r));
  if (out.result.figures.assigned.size() < p.team.robotCount())
    EXPECT_THAT(out.unserved, HasSubstr("robots not served"));
  else
    EXPECT_TRUE(out.unserved.empty());
}

/// What a driver sent, in order.
struct Sent {
  std::mutex mutex;
  std::vector<nlohmann::json> objects;
  service::OnlineDriver::Sink sink() {
    return [this](const nlohmann::ordered_json& j) {
      const std::lock_guard lock(mutex);
      objects.push_back(nlohmann::json::parse(j.dump()));
    };
  }
};

OnlineParams quiet() {
  OnlineParams p;
  p.improveAlgo = "ca";
  p.improveParams = {{"trials", 50}};
  return p;
}

TEST(OnlineDriver, EveryPlanItSendsIsAValidSolutionOfTheTeamAtThatTime) {
  Sent sent;
  service::OnlineDriverOptions options;
  options.improveSeconds = 0;
  service::OnlineDriver driver(dissertation(), quiet(), options, sent.sink());
  ASSERT_EQ(sent.objects.size(), 1U);
  EXPECT_EQ(sent.objects[0]["type"], "plan");
  EXPECT_EQ(sent.objects[0]["version"], 1);
  EXPECT_EQ(driver.submit(R"({"event":"leave","robot":"r3"})", 1), std::nullopt);
  const auto refused = driver.submit("{not json", 2);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(*refused, HasSubstr("<stdin>:2: not valid JSON"));
  EXPECT_TRUE(driver.submit(R"({"event":"leave","robot":"nobody"})", 3).has_value());
  driver.finish();
  EXPECT_EQ(driver.refused(), 2U);
  ASSERT_GE(sent.objects.size(), 4U);
  EXPECT_EQ(sent.objects[2]["type"], "error");
  EXPECT_EQ(sent.objects[2]["line"], 2);
  EXPECT_EQ(sent.objects[3]["line"], 3);
  // The last plan is the session's, a valid solution of the team without r3.
  const Problem now = driver.session().problem();
  for (const auto& j : sent.objects)
    if (j["type"] == "plan" && j["version"] == driver.session().plan().version) {
      const SolutionDocument doc = parseSolutionText(j["solution"].dump(), "plan");
      EXPECT_TRUE(checkSolution(now, doc).valid());
      for (const auto& r : j["assigned"]) EXPECT_NE(r, "r3");
    }
}

TEST(OnlineDriver, ImprovesAfterAnEventAndStopsWhenCancelled) {
  Sent sent;
  std::atomic<bool> cancel{false};
  service::OnlineDriverOptions options;
  options.improveSeconds = 30;  // cut short by the cancellation
  options.cancel = &cancel;
  OnlineParams params = quiet();
  params.improveAlgo = "ra";
  params.improveParams = {{"trials", 100000000}};
  service::OnlineDriver driver(generateApplication(Application::A, 10, 1), params, options, sent.sink());
  cancel.store(true);
  driver.finish();  // returns once the improver has seen the cancellation
  for (const auto& j : sent.objects) EXPECT_NE(j["type"], "error") << j.dump();
}

TEST(ChunkExchange, ReadsBackWhatItWritesInBothFormats) {
  const Problem p = dissertation();
  const SolveResult r = makeSolver("ca")->solve(p, Termination{});
  std::vector<StoredChunk> stored;
  for (FirstLevelChunk& c : harvestChunks(p, r.solution)) {
    StoredChunk s;
    s.id = static_cast<std::int64_t>(stored.size()) + 1;
    s.chunk = std::move(c);
    s.usage.trials = 4;
    s.usage.successes = 3;
    stored.push_back(std::move(s));
  }
  ASSERT_FALSE(stored.empty());
  const auto coalitions = harvestCoalitions(p, r.solution);
  const service::ChunkExchange json = service::parseChunkExchange(service::chunkExchangeJson(stored, coalitions), "x");
  ASSERT_EQ(json.chunks.size(), stored.size());
  ASSERT_EQ(json.records.size(), stored.size()) << "the evidence travels with the JSON";
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(json.chunks[i].key(), stored[i].chunk.key());
    EXPECT_EQ(json.records[i].trials, 4);
    EXPECT_EQ(json.records[i].successes, 3);
  }
  ASSERT_EQ(json.coalitions.size(), coalitions.size());
  for (std::size_t i = 0; i < coalitions.size(); ++i) EXPECT_EQ(json.coalitions[i].key(), coalitions[i].key());
  const service::ChunkExchange text = service::parseChunkExchange(service::chunkExchangeText(stored, coalitions), "x");
  ASSERT_EQ(text.chunks.size(), stored.size());
  for (std::size_t i = 0; i < stored.size(); ++i) EXPECT_EQ(text.chunks[i].key(), stored[i].chunk.key());
  EXPECT_EQ(text.coalitions.size(), coalitions.size());
}

/// The first chunk of the dissertation's hand-built solution with two nodes or more, as the
/// exchange's JSON writes it.
nlohmann::json exportedChunks() {
  const Problem p = dissertation();
  std::vector<StoredChunk> stored;
  for (FirstLevelChunk& c : harvestChunks(p, test::dissertationSolution(p)))
    if (c.nodes.size() >= 2) stored.push_back({1, std::move(c), {}});
  return nlohmann::json::parse(service::chunkExchangeJson(stored, {}));
}

TEST(ChunkExchange, AChunkHarvestingCouldNotHaveMadeIsRefusedNamingTheRule) {
  const nlohmann::json good = exportedChunks();
  ASSERT_FALSE(good["chunks"].empty());
  EXPECT_NO_THROW(static_cast<void>(service::parseChunkExchange(good.dump(), "in.json")));
  const auto refusal = [](const nlohmann::json& doc) {
    try {
      static_cast<void>(service::parseChunkExchange(doc.dump(), "in.json"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  nlohmann::json cyclic = good;  // the poison of the issue: an edge back into the flow
  auto& edges = cyclic["chunks"][0]["edges"];
  const nlohmann::json back = {{"from", edges[0]["to"]}, {"to", edges[0]["from"]}, {"info", edges[0]["info"]}};
  edges.push_back(back);
  EXPECT_THAT(refusal(cyclic), HasSubstr("chunk 0: its edges form a cycle"));
  nlohmann::json loop = good;
  loop["chunks"][0]["edges"].push_back({{"from", 0}, {"to", 0}, {"info", "f1"}});
  EXPECT_THAT(refusal(loop), HasSubstr("chunk 0: node 0 feeds itself"));
  nlohmann::json unnamed = good;
  unnamed["chunks"][0]["nodes"][0]["schema"] = "";
  EXPECT_THAT(refusal(unnamed), HasSubstr("chunk 0: node 0 has an empty schema name"));
  nlohmann::json fingerprint = good;
  fingerprint["chunks"][0]["fingerprint"] = "zz";
  EXPECT_THAT(refusal(fingerprint), HasSubstr("chunk 0: its fingerprint must be 16 lower-case hex digits"));
  nlohmann::json negative = good;
  negative["chunks"][0]["cost"] = -1;
  EXPECT_THAT(refusal(negative), HasSubstr("chunk 0: its cost must be finite and >= 0"));
  nlohmann::json idle = good;
  idle["chunks"][0]["nodes"].push_back({{"schema", "ps1_gps"}, {"robot", 0}});
  idle["chunks"][0]["schemas"] = idle["chunks"][0]["nodes"].size();
  EXPECT_THAT(refusal(idle), HasSubstr("has no path to the output"));
  for (const auto& [path, what] : {std::pair{"/chunks/0/colour", "chunk 0: unknown key 'colour'"},
                                   std::pair{"/chunks/0/nodes/0/colour", "chunk 0 node 0: unknown key 'colour'"},
                                   std::pair{"/chunks/0/edges/0/colour", "chunk 0 edge 0: unknown key 'colour'"},
                                   std::pair{"/chunks/0/usage/colour", "chunk 0 usage: unknown key 'colour'"},
                                   std::pair{"/colour", "the document: unknown key 'colour'"}}) {
    nlohmann::json extra = good;
    extra[nlohmann::json::json_pointer(path)] = "red";
    EXPECT_THAT(refusal(extra), HasSubstr(what));
  }
  nlohmann::json miscounted = good;
  miscounted["chunks"][0]["schemas"] = 99;
  EXPECT_THAT(refusal(miscounted), HasSubstr("'schemas' must be the number of its nodes"));
  nlohmann::json twoOutputs = good;
  twoOutputs["chunks"][0]["edges"].push_back({{"from", 0}, {"to", "output"}, {"info", good["chunks"][0]["output"]}});
  EXPECT_THAT(refusal(twoOutputs), HasSubstr("one output edge, has 2"));
  // The text format refuses the same chunk (its own reader, the same rules).
  const auto chunk = chunkFromJson(cyclic["chunks"][0]);
  std::vector<StoredChunk> stored{{1, chunk, {}}};
  try {
    static_cast<void>(service::parseChunkExchange(service::chunkExchangeText(stored, {}), "in.txt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cycle"));
  }
}

TEST(ChunkExchange, VersionTwoCarriesTheFiguresAndTheEvidenceAndRefusesBadOnes) {
  nlohmann::json doc = exportedChunks();
  EXPECT_EQ(doc.at("format"), service::kChunkExchangeFormat);
  doc["chunks"][0]["usage"] = {{"harvested", 3}, {"used", 2}, {"last_used", 99}, {"trials", 4}, {"successes", 1}};
  doc["evidence"] = {{{"schema", "s"}, {"robot_type", "t"}, {"robot", "r"}, {"trials", 2}, {"successes", 1}}};
  const service::ChunkExchange x = service::parseChunkExchange(doc.dump(), "in.json");
  EXPECT_EQ(x.version, 2);
  ASSERT_EQ(x.usage.size(), x.chunks.size());
  EXPECT_EQ(x.usage[0].harvested, 3);
  EXPECT_EQ(x.usage[0].lastUsed, 99);
  ASSERT_EQ(x.evidence.size(), 1u);
  EXPECT_EQ(x.evidence[0].robot, "r");
  nlohmann::json older = doc;  // version 1: no evidence key, and only trials/successes count
  older["format"] = service::kChunkExchangeFormatV1;
  EXPECT_THROW(static_cast<void>(service::parseChunkExchange(older.dump(), "in.json")), InputError);
  older.erase("evidence");
  const service::ChunkExchange v1 = service::parseChunkExchange(older.dump(), "in.json");
  EXPECT_EQ(v1.version, 1);
  EXPECT_TRUE(v1.usage.empty());
  EXPECT_EQ(v1.records.at(0).trials, 4);
  for (const auto& [where, bad] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"/chunks/0/usage/used", -1}, {"/evidence/0/successes", 3}, {"/evidence/0/extra", 1}}) {
    nlohmann::json wrong = doc;
    wrong[nlohmann::json::json_pointer(where)] = bad;
    EXPECT_THROW(static_cast<void>(service::parseChunkExchange(wrong.dump(), "in.json")), InputError) << where;
  }
}

TEST(ChunkExchange, BadDocumentsNameTheSourceAndLine) {
  try {
    static_cast<void>(
        service::parseChunkExchange("{\n \"format\": \"sbcorla-chunks/1\",\n \"chunks\": [\n", "in.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("in.json:4"));
  }
  EXPECT_THROW(static_cast<void>(service::parseChunkExchange(R"({"format":"other"})", "in.json")), InputError);
  EXPECT_THROW(static_cast<void>(service::parseChunkExchange(
                   R"({"format":"sbcorla-chunks/1","chunks":[],"x":1,"coalitions":[{"roles":1}]})", "in.json")),
               InputError);
  for (const std::string& bad : {"{\"format\": \"sbcorla-chunks/1\", \"chunks\": " + std::string(100000, '[') + "}",
                                 std::string("{\"format\": \"sbcorla-\xc0\xaf"
                                             "chunks/1\", \"chunks\": []}")}) {
    try {
      static_cast<void>(service::parseChunkExchange(bad, "in.json"));
      FAIL();
    } catch (const InputError& e) {  // the nesting limit, and an overlong form of '/'
      EXPECT_THAT(e.what(), HasSubstr("in.json:1"));
    }
  }
}

TEST(ChunkExchange, TheTextFormatRefusesBytesThatAreNotUtf8NamingTheLine) {
  // Found by fuzz_chunk_import: a schema name with the byte 0x9c was read, and writing the
  // chunks back as JSON threw nlohmann's type_error.
  const std::string text =
      "# chunks\n$ 0 4.5 1 1 f1 4 self fingerprint 3c9eca330d4ed9e4\nrobot 1 4 self\nn0 ps1_\x9c - 4 self 0 -> "
      "out:f1\n$$\n";
  try {
    static_cast<void>(service::parseChunkExchange(text, "in.txt"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("in.txt:4"));
    EXPECT_THAT(e.what(), HasSubstr("not UTF-8"));
  }
}

}  // namespace
}  // namespace sbcorla
