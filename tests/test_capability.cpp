// Chunk roles matched by capability (issue 18, item 1): a robot plays a role when it has
// every schema the role runs, whatever its type's name; never when it lacks one.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sbcorla/chunks/capability.hpp"
#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

std::string exampleText(const char* file) {
  std::ifstream in(test::sourceDir() / "examples" / "dissertation" / file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The dissertation's team with its text edited (type labels renamed, a sensor removed).
Problem editedDissertation(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = exampleText("team.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  ParsedTeamFile parsed = parseTeamText(text, "team.yaml");
  Task task = parseTaskText(exampleText("task.yaml"), "task.yaml", parsed.team);
  return Problem{std::move(parsed.team), std::move(task)};
}

/// The three chunks of the hand-built solution (test_chunks), by output role: type 5's own
/// GPS, type 4's derivation from a type-5 teammate, type 6's relay through a type-4 robot.
std::vector<FirstLevelChunk> dissertationChunks() {
  const Problem p = test::dissertation();
  return harvestChunks(p, test::dissertationSolution(p));
}

const FirstLevelChunk& chunkFor(const std::vector<FirstLevelChunk>& chunks, const std::string& type) {
  for (const auto& c : chunks)
    if (c.receiverType() == type) return c;
  throw std::logic_error("no chunk for type " + type);
}

TEST(Capability, RoleNeedsAreTheSchemasTheRoleRuns) {
  const auto chunks = dissertationChunks();
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(capabilitySignature(chunkFor(chunks, "5"), kChunkSelf), "ps1_gps");
  const FirstLevelChunk& derive = chunkFor(chunks, "4");
  EXPECT_EQ(capabilitySignature(derive, kChunkSelf), "cs_own,ps4,ps5");  // receives f2, measures f3, derives f1
  EXPECT_EQ(capabilitySignature(derive, 1), "cs_own,ps1_gps");           // the GPS teammate sends its f1
  EXPECT_EQ(capabilitySignature(chunkFor(chunks, "6"), kChunkSelf), "cs_other");  // only receives
}

TEST(Capability, RobotsPlayRolesWhoseSchemasTheyHave) {
  const Problem p = test::dissertation();
  const auto chunks = dissertationChunks();
  const RobotId r1 = *p.team.findRobot("r1"), r3 = *p.team.findRobot("r3"), r5 = *p.team.findRobot("r5");
  const auto& gps = chunkFor(chunks, "5");
  const auto& relay = chunkFor(chunks, "6");
  EXPECT_TRUE(playableRoles(p.team, r1, gps).empty());  // comm only: no GPS
  EXPECT_EQ(playableRoles(p.team, r3, gps), std::vector<ChunkRole>{kChunkSelf});
  EXPECT_EQ(playableRoles(p.team, r1, relay), std::vector<ChunkRole>{kChunkSelf});
  // r5 (laser, camera, comm) can receive the relay and is the relay's deriving helper.
  const auto roles = playableRoles(p.team, r5, relay);
  ASSERT_GE(roles.size(), 2u);
  EXPECT_EQ(roles[0], kChunkSelf);
  EXPECT_EQ(relay.robotTypes[roles[1]], "4");
}

TEST(Capability, TypeNamesDoNotMatterOnlySchemas) {
  // Every label renamed: no chunk's type name is in the team, yet every role is playable.
  const Problem renamed = editedDissertation({{"type: \"6\"", "type: relay"},
                                              {"type: \"6\"", "type: relay"},
                                              {"type: \"5\"", "type: gps_bot"},
                                              {"type: \"5\"", "type: gps_bot"},
                                              {"type: \"4\"", "type: camera_bot"}});
  const auto chunks = dissertationChunks();
  const ChunkLibrary library(renamed, chunks);
  EXPECT_EQ(library.relevant().size(), 3u);
  EXPECT_EQ(library.substituted(), 3u);
  EXPECT_TRUE(library.gaps().empty());
  EcaParams params;
  ChunkSearchSolver eca(params, false, chunks);
  const SolveResult r = eca.solve(renamed, Termination{});
  ASSERT_TRUE(validate(renamed, r.solution).valid()) << test::dump(validate(renamed, r.solution));
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 17.0, 1e-9);  // the hand-built optimum, as with the original names
}

TEST(Capability, ARobotLackingARolesSchemaNeverPlaysIt) {
  // r5 without its camera: no robot runs ps5, so the derivation and the relay (whose helper
  // derives) cannot be played; only the GPS chunk stays, and only r3 and r4 are served.
  const Problem p = editedDissertation({{"sensors: [laser, camera, comm], type: \"4\"", "sensors: [laser, comm]"}});
  const auto chunks = dissertationChunks();
  const ChunkLibrary library(p, chunks);
  ASSERT_EQ(library.relevant().size(), 1u);
  EXPECT_EQ(library.relevant()[0].receiverType(), "5");
  EcaParams params;
  ChunkSearchSolver eca(params, false, chunks);
  const SolveResult r = eca.solve(p, Termination{});
  ASSERT_TRUE(validate(p, r.solution).valid());
  std::vector<std::string> served;
  for (RobotId id : r.figures.assigned) served.push_back(p.team.robot(id).id);
  EXPECT_EQ(served, (std::vector<std::string>{"r3", "r4"}));
}

TEST(CapabilityCli, ListShowsTheChunksARobotCanPlay) {
  test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string team = (ex / "team.yaml").string(), task = (ex / "task.yaml").string();
  const auto repo = (dir.path() / "scs.db").string();
  ASSERT_EQ(test::runCli({"chunks", "harvest", "--repo", repo, "--team", team, "--task", task, "--solution",
                          (ex / "solution.json").string()})
                .exitCode,
            0);
  auto r = test::runCli({"chunks", "list", "--repo", repo, "--robot", "r1", "--team", team});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("1 of 3 chunks can use robot r1 (type 6)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plays: self"), std::string::npos) << r.out;
  r = test::runCli({"chunks", "list", "--repo", repo, "--robot", "r5", "--team", team});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("2 of 3 chunks can use robot r5 (type 4)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plays: self,helper1"), std::string::npos) << r.out;
  r = test::runCli({"chunks", "list", "--repo", repo, "--robot", "nobody", "--team", team});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("no robot 'nobody'"), std::string::npos) << r.err;
  r = test::runCli({"chunks", "list", "--repo", repo, "--robot", "r1"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--robot and --team go together"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sbcorla
