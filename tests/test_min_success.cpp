// A task's min_success (issue 19, item 3): a robot counts as served only when its goal
// closure succeeds often enough under the current estimates. Hand-worked closures on the
// specification's example, the solution file's record of what it was judged with, every
// solver against the exhaustive reference, and the registry's guard on proofs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/chunks/coalition_search.hpp"
#include "sbcorla/chunks/eca_v2.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/hybrid.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "support/brute_force.hpp"
#include "support/fixtures.hpp"
#include "support/paths.hpp"
#include "support/random_problem.hpp"

namespace sbcorla {
namespace {

std::filesystem::path specDir() { return test::sourceDir() / "tests" / "data" / "spec_example"; }

Problem specProblem() { return readProblem(specDir() / "team.yaml", specDir() / "task.yaml"); }

TeamSolution specSolution(const Problem& p) {
  return resolveSolution(p, readSolutionFile(specDir() / "solution.json")).solution;
}

RobotId robot(const Problem& p, const std::string& id) { return *p.team.findRobot(id); }
SchemaId schema(const Problem& p, const std::string& name) { return *p.team.findSchema(name); }

std::vector<std::string> assignedIds(const Problem& p, const SolutionFigures& f) {
  std::vector<std::string> ids;
  for (RobotId r : f.assigned) ids.push_back(p.team.robot(r).id);
  return ids;
}

// r1's closure: ps1_laser, ps5, ps3 and cs_other's two ends (docs/model.md, 3.6); r5's is
// its ps1_laser alone.
constexpr double kR1Closure = 0.97 * 0.95 * 0.99 * 0.98 * 0.98;

TEST(MinSuccess, HandWorkedClosuresOfTheSpecExample) {
  Problem p = specProblem();
  const TeamSolution s = specSolution(p);
  EXPECT_NEAR(kR1Closure, 0.876159, 1e-6);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r1")), kR1Closure, 1e-12);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r5")), 0.97, 1e-12);
  EXPECT_DOUBLE_EQ(closureSuccess(p, s, robot(p, "r3")), 1.0);  // no goal edge
  EXPECT_EQ(assignedIds(p, computeFigures(p, s)), (std::vector<std::string>{"r1", "r5"}));

  p.task.minSuccess = 0.87;
  EXPECT_EQ(assignedIds(p, computeFigures(p, s)), (std::vector<std::string>{"r1", "r5"}));
  p.task.minSuccess = 0.88;
  const SolutionFigures dropped = computeFigures(p, s);
  EXPECT_EQ(assignedIds(p, dropped), (std::vector<std::string>{"r5"}));
  // The floor decides who is served, not what the plan costs or how likely it all succeeds.
  EXPECT_NEAR(dropped.cost, 9.5, 1e-12);
  EXPECT_NEAR(dropped.successProbability, kR1Closure, 1e-12);
  EXPECT_TRUE(validate(p, s).valid());  // serving nobody reliably is no rule broken
}

TEST(MinSuccess, AnEstimateChangesTheClosuresHoldingThatInstanceOnly) {
  Problem p = specProblem();
  const TeamSolution s = specSolution(p);
  // The receiving end of cs_other runs on r1: only r1's closure holds it.
  p.estimates.set(robot(p, "r1"), schema(p, "cs_other"), 0.5);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r1")), 0.97 * 0.95 * 0.99 * 0.98 * 0.5, 1e-12);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r5")), 0.97, 1e-12);
  // cs_other on r5 (the sending end) is a different (robot, schema): untouched.
  EXPECT_NEAR(computeFigures(p, s).successProbability, 0.97 * 0.95 * 0.99 * 0.98 * 0.5, 1e-12);
  // r5's camera schema feeds r1 only, though it runs on r5.
  p.estimates.clear();
  p.estimates.set(robot(p, "r5"), schema(p, "ps5"), 0.5);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r1")), 0.97 * 0.5 * 0.99 * 0.98 * 0.98, 1e-12);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r5")), 0.97, 1e-12);
  // An estimate for a schema the plan does not use changes nothing.
  p.estimates.clear();
  p.estimates.set(robot(p, "r3"), schema(p, "ps1_gps"), 0.1);
  EXPECT_NEAR(closureSuccess(p, s, robot(p, "r1")), kR1Closure, 1e-12);
  EXPECT_THROW(p.estimates.set(0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(p.estimates.set(0, 0, 1.5), std::invalid_argument);
}

TEST(MinSuccess, CheckReportsAnAssignedListThatIgnoresTheFloor) {
  Problem p = specProblem();
  const SolutionDocument doc = readSolutionFile(specDir() / "solution.json");  // assigned [r1, r5]
  EXPECT_TRUE(checkSolution(p, doc).valid());
  p.task.minSuccess = 0.87;
  EXPECT_TRUE(checkSolution(p, doc).valid());
  p.task.minSuccess = 0.88;
  const ValidationReport report = checkSolution(p, doc);
  EXPECT_FALSE(report.valid());
  ASSERT_TRUE(report.has(Rule::Figures)) << test::dump(report);
  EXPECT_EQ(report.violations.size(), 1u) << test::dump(report);
  EXPECT_NE(report.violations.front().message.find("assigned"), std::string::npos);
  EXPECT_FALSE(report.has(Rule::Reference));
}

// ---------------------------------------------------------------------------------------
// The solution file's `judged_with`.

TEST(MinSuccess, SolutionFileRecordsWhatItWasJudgedWithAndCheckUsesIt) {
  const Problem plain = specProblem();
  const TeamSolution s = specSolution(plain);
  // Without a floor or estimates nothing is recorded (files as before).
  EXPECT_FALSE(solutionToJson(plain, s, "hand").contains("judged_with"));

  Problem p = plain;
  p.task.minSuccess = 0.6;
  p.estimates.set(robot(p, "r1"), schema(p, "cs_other"), 0.7);  // r1: 0.97*0.95*0.99*0.98*0.7 = 0.626
  const auto j = solutionToJson(p, s, "hand");
  ASSERT_TRUE(j.contains("judged_with"));
  EXPECT_DOUBLE_EQ(j["judged_with"]["min_success"].get<double>(), 0.6);
  ASSERT_EQ(j["judged_with"]["estimates"].size(), 1u);
  EXPECT_EQ(j["judged_with"]["estimates"][0]["robot"], "r1");
  EXPECT_EQ(j["judged_with"]["estimates"][0]["schema"], "cs_other");
  EXPECT_DOUBLE_EQ(j["judged_with"]["estimates"][0]["success"].get<double>(), 0.7);

  test::TempDir dir;
  const auto file = dir.path() / "judged.json";
  writeSolutionFile(file, p, s, "hand");
  const SolutionDocument doc = readSolutionFile(file);
  ASSERT_TRUE(doc.judgedWith);
  ASSERT_TRUE(doc.judgedWith->minSuccess);
  EXPECT_DOUBLE_EQ(*doc.judgedWith->minSuccess, 0.6);
  ASSERT_EQ(doc.judgedWith->estimates.size(), 1u);
  EXPECT_EQ(doc.judgedWith->estimates[0].robot, "r1");
  EXPECT_EQ(doc.judgedWith->estimates[0].schema, "cs_other");
  EXPECT_DOUBLE_EQ(doc.judgedWith->estimates[0].success, 0.7);
  // Written again from what was read: the same text.
  EXPECT_EQ(solutionToJson(p, resolveSolution(p, doc).solution, "hand").dump(), j.dump());

  // `check` reads the problem files, which hold no estimates: the recorded ones decide.
  Problem files = plain;
  files.task.minSuccess = 0.6;
  const ValidationReport report = checkSolution(files, doc);
  EXPECT_TRUE(report.valid()) << test::dump(report);
  EXPECT_NEAR(report.figures.successProbability, 0.97 * 0.95 * 0.99 * 0.98 * 0.7, 1e-12);
  EXPECT_EQ(assignedIds(files, report.figures), (std::vector<std::string>{"r1", "r5"}));
  // Judged with the task's floor: raised above r1's recorded closure, r1 is not served.
  files.task.minSuccess = 0.65;
  const ValidationReport raised = checkSolution(files, doc);
  EXPECT_TRUE(raised.has(Rule::Figures)) << test::dump(raised);
  EXPECT_EQ(assignedIds(files, raised.figures), (std::vector<std::string>{"r5"}));
  // The same file without its record is judged with the declared successes: its reported
  // success probability no longer agrees.
  auto bare = j;
  bare.erase("judged_with");
  files.task.minSuccess = 0.6;
  const ValidationReport unrecorded = checkSolution(files, parseSolutionText(bare.dump(), "bare.json"));
  EXPECT_TRUE(unrecorded.has(Rule::Figures)) << test::dump(unrecorded);
}

TEST(MinSuccess, SolveRecordsTheFloorAndCheckJudgesWithTheTasks) {
  test::TempDir dir;
  const auto ex = test::specExample();
  const auto team = dir.write("team.yaml", ex.team).string();
  const auto task = dir.write("task.yaml", "requires: [f1]\nmin_success: 0.88\n").string();
  const auto lax = dir.write("lax.yaml", "requires: [f1]\nmin_success: 0.5\n").string();
  const auto out = (dir.path() / "ca.json").string();
  const auto solved = test::runCli({"solve", "--team", team, "--task", task, "--algo", "ca", "--out", out});
  ASSERT_EQ(solved.exitCode, 0) << solved.err;
  const auto j = nlohmann::json::parse(test::readText(out));
  ASSERT_TRUE(j.contains("judged_with")) << j.dump(1);
  EXPECT_DOUBLE_EQ(j["judged_with"]["min_success"].get<double>(), 0.88);
  EXPECT_TRUE(j["judged_with"]["estimates"].empty());
  // Every assigned robot of the file meets the floor, so check agrees; judged with a lower
  // floor the same file may under-report (then it is the figures that disagree).
  const auto check = test::runCli({"check", "--team", team, "--task", task, "--solution", out});
  EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
  const Problem p = readProblem(team, task);
  for (const auto& id : j["assigned"]) {
    const RobotId r = robot(p, id.get<std::string>());
    EXPECT_GE(closureSuccess(p, resolveSolution(p, readSolutionFile(out)).solution, r), 0.88 - 1e-12) << id;
  }
  const auto laxCheck = test::runCli({"check", "--team", team, "--task", lax, "--solution", out, "--json"});
  const auto verdict = nlohmann::json::parse(laxCheck.out);
  EXPECT_GE(verdict["assigned"].size(), j["assigned"].size());
}

TEST(MinSuccess, RecordedEstimatesNameTheTeamsRobotsAndSchemas) {
  const Problem p = specProblem();
  auto text = [](const std::string& judged) {
    return R"({"format": "sbcorla-solution/1", "nodes": [], "edges": [], "judged_with": )" + judged + "}";
  };
  const auto report =
      checkSolution(p, parseSolutionText(text(R"({"estimates": [{"robot": "r9", "schema": "ps5", "success": 0.5},
                                                 {"robot": "r1", "schema": "ps77", "success": 0.5}]})"),
                                         "s.json"));
  EXPECT_FALSE(report.valid());
  const std::string all = test::dump(report);
  EXPECT_NE(all.find("judged_with estimate #0: unknown robot 'r9'"), std::string::npos) << all;
  EXPECT_NE(all.find("judged_with estimate #1: unknown schema 'ps77'"), std::string::npos) << all;
  EXPECT_TRUE(report.has(Rule::Reference));
  // An empty record is valid: declared successes.
  EXPECT_TRUE(checkSolution(p, parseSolutionText(text("{}"), "s.json")).valid());

  struct Bad {
    std::string judged, message;
  };
  for (const Bad& b : std::vector<Bad>{
           {R"([])", "'judged_with' must be a JSON object"},
           {R"({"floor": 1})", "unknown key 'floor'"},
           {R"({"min_success": "high"})", "judged_with: 'min_success' must be a number"},
           {R"({"min_success": 1.5})", "judged_with: 'min_success' must be in [0, 1]"},
           {R"({"estimates": {}})", "judged_with: 'estimates' must be a list"},
           {R"({"estimates": [{"robot": "r1", "schema": "ps5"}]})", "judged_with estimate #0: missing 'success'"},
           {R"({"estimates": [{"robot": "r1", "schema": "ps5", "success": 0}]})",
            "judged_with estimate #0: 'success' must be in (0, 1]"},
           {R"({"estimates": [{"robot": "r1", "schema": "ps5", "success": 0.5, "why": 1}]})",
            "judged_with estimate #0: unknown key 'why'"},
           {R"({"estimates": [{"schema": "ps5", "success": 0.5}]})", "judged_with estimate #0: missing 'robot'"},
       }) {
    try {
      (void)parseSolutionText(text(b.judged), "s.json");
      ADD_FAILURE() << "accepted " << b.judged;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos) << e.what() << "\n  for " << b.judged;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Solvers.

// One robot, two ways to localise: GPS, cheap and unreliable; laser, dearer and reliable.
Problem cheapOrReliable() {
  const auto parsed = parseTeamText(R"(
sensors:
  gps: {cost: 1}
  laser: {cost: 1}
info_types:
  f1: {about: self}
schemas:
  - {name: by_gps,   kind: perceptual, sensors: [gps],   output: f1, cost: 1, success: 0.5}
  - {name: by_laser, kind: perceptual, sensors: [laser], output: f1, cost: 3, success: 0.99}
robots:
  - {id: r1, sensors: [gps, laser]}
  - {id: r2, sensors: [gps, laser]}
)",
                                    "cheap.yaml");
  Problem p{parsed.team, parseTaskText("requires: [f1]\n", "task.yaml", parsed.team)};
  return p;
}

std::vector<std::string> schemasUsed(const Problem& p, const TeamSolution& s) {
  std::vector<std::string> names;
  for (const SchemaInstance& n : s.nodes) names.push_back(p.team.schema(n.schema).name);
  std::sort(names.begin(), names.end());
  return names;
}

TEST(MinSuccess, CaPaysForTheReliableFlow) {
  Problem p = cheapOrReliable();
  CaSolver ca;
  SolveResult r = ca.solve(p, Termination{});
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 4.0, 1e-12);  // by_gps twice and gps twice
  EXPECT_EQ(schemasUsed(p, r.solution), (std::vector<std::string>{"by_gps", "by_gps"}));

  p.task.minSuccess = 0.9;
  r = ca.solve(p, Termination{});
  ASSERT_TRUE(validate(p, r.solution).valid());
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 8.0, 1e-12);
  EXPECT_EQ(schemasUsed(p, r.solution), (std::vector<std::string>{"by_laser", "by_laser"}));

  // Execution taught that r2's GPS works: r2 goes back to it, r1 keeps the laser.
  p.estimates.set(robot(p, "r2"), schema(p, "by_gps"), 0.95);
  r = ca.solve(p, Termination{});
  EXPECT_TRUE(r.figures.complete);
  EXPECT_NEAR(r.figures.cost, 6.0, 1e-12);
  for (const SchemaInstance& n : r.solution.nodes)
    EXPECT_EQ(p.team.schema(n.schema).name, n.robot == robot(p, "r2") ? "by_gps" : "by_laser");

  // Above every flow: nobody can be served.
  p.task.minSuccess = 0.995;
  r = ca.solve(p, Termination{});
  EXPECT_TRUE(r.figures.assigned.empty());
  EXPECT_TRUE(validate(p, r.solution).valid());

  // The exact solver agrees, and proves it (one required type: its flows carry the floor).
  p.task.minSuccess = 0.9;
  const SolveResult exact = makeSolver("exact")->solve(p, Termination{}.timeLimit(30));
  EXPECT_EQ(exact.status, SolveStatus::Optimal);
  EXPECT_NEAR(exact.figures.cost, 6.0, 1e-12);
  const auto brute = test::bruteForceOptimum(p, false);
  ASSERT_TRUE(brute.exhausted);
  EXPECT_NEAR(brute.figures.cost, 6.0, 1e-12);
  EXPECT_EQ(compareSolutions(exact.figures, brute.figures), 0);
}

/// A random small problem with random estimates and a floor.
Problem floored(std::uint64_t seed, double floor) {
  Problem p = test::randomProblem(seed, 2, 4);
  Rng rng(seed + 1);
  for (RobotId r = 0; r < p.team.robotCount(); ++r)
    for (SchemaId s : p.team.schemasOf(r))
      if (rng.chance(0.3)) p.estimates.set(r, s, 0.8 + 0.2 * rng.uniform());
  p.task.minSuccess = floor;
  return p;
}

struct SolverRun {
  std::string name;
  SolveResult result;
};

std::vector<SolverRun> runAll(const Problem& p) {
  std::vector<SolverRun> runs;
  auto run = [&](const std::string& name, Solver& solver) {
    runs.push_back({name, solver.solve(p, Termination{}.timeLimit(10))});
  };
  run("ca", *makeSolver("ca", {{"trials", 100}}));
  run("ra", *makeSolver("ra", {{"trials", 100}, {"seed", 3}}));
  run("sensors", *makeSolver("sensors", {{"trials", 30}, {"random_trials", 30}, {"seed", 3}}));
  run("el", *makeSolver("el", {{"population", 60}, {"generations", 15}, {"seed", 3}, {"threads", 1}}));
  run("exact", *makeSolver("exact"));
  HybridSolver hybrid(HybridParams{{"ca", "ra", "exact"}, 1, 0, ""});
  run("hybrid", hybrid);
  // The chunk searches learn from a plan made without the floor: chunks it would serve
  // unreliably with must be refused.
  Problem unfloored = p;
  unfloored.task.minSuccess.reset();
  unfloored.estimates.clear();
  const SolveResult teacher = CaSolver().solve(unfloored, Termination{});
  EcaV2Params v2;
  v2.ca.trials = 100;
  EcaV2Solver eca2(v2, harvestChunks(unfloored, teacher.solution));
  run("eca2", eca2);
  Eca3Params e3;
  e3.seed = 3;
  e3.orderings = 256;
  CoalitionSearchSolver eca3(e3, harvestCoalitions(unfloored, teacher.solution));
  run("eca3", eca3);
  return runs;
}

TEST(MinSuccess, EverySolverMeetsTheFloorAndNoneBeatsTheExhaustiveOptimum) {
  int compared = 0, floorMattered = 0, exactProofs = 0, exactProofsSeveralTypes = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const Problem p = floored(static_cast<std::uint64_t>(seed) * 7919, 0.85);
    const auto brute = test::bruteForceOptimum(p, false, 2'000'000);
    if (!brute.exhausted) continue;
    ++compared;
    const std::string where = "seed " + std::to_string(seed);
    // The reference itself respects the floor.
    ASSERT_TRUE(brute.best);
    for (RobotId r : brute.figures.assigned) EXPECT_GE(closureSuccess(p, *brute.best, r), 0.85 - 1e-12) << where;
    Problem unfloored = p;
    unfloored.task.minSuccess.reset();
    const auto free = test::bruteForceOptimum(unfloored, false, 2'000'000);
    if (free.exhausted && compareSolutions(free.figures, brute.figures) != 0) ++floorMattered;

    for (const SolverRun& run : runAll(p)) {
      const std::string what = where + ", " + run.name;
      const SolveResult& r = run.result;
      const ValidationReport report = validate(p, r.solution);
      ASSERT_TRUE(report.valid()) << what << "\n" << test::dump(report);
      EXPECT_EQ(report.figures.assigned, r.figures.assigned) << what;
      EXPECT_NEAR(report.figures.cost, r.figures.cost, 1e-9) << what;
      for (RobotId robot : r.figures.assigned)
        EXPECT_GE(closureSuccess(p, r.solution, robot), 0.85 - 1e-12) << what << ": robot " << robot;
      EXPECT_GE(compareSolutions(r.figures, brute.figures), 0)
          << what << ": better than the optimum\n"
          << solutionToJson(p, r.solution, run.name).dump() << "\n"
          << solutionToJson(p, *brute.best, "brute").dump() << "\nbrute figures " << brute.figures.assigned.size()
          << " " << brute.figures.cost << " " << brute.figures.successProbability;
      if (run.name == "exact" || run.name == "hybrid") {
        if (r.status == SolveStatus::Optimal) {
          EXPECT_EQ(compareSolutions(r.figures, brute.figures), 0) << what;
          if (run.name == "exact") {
            ++exactProofs;
            if (p.task.required.size() > 1) ++exactProofsSeveralTypes;
          }
        }
        // A bound it keeps holds for the optimum.
        if (r.bound && r.bound->costLower && r.bound->assignedUpper == brute.figures.assigned.size()) {
          EXPECT_LE(*r.bound->costLower, brute.figures.cost + 1e-6) << what;
        }
        if (r.bound) {
          EXPECT_GE(r.bound->assignedUpper, brute.figures.assigned.size()) << what;
        }
      } else {
        EXPECT_NE(r.status, SolveStatus::Optimal) << what;
      }
    }
  }
  EXPECT_GE(compared, 8);
  EXPECT_GE(floorMattered, 1);  // the floor changed the optimum somewhere: the test tests it
  EXPECT_GE(exactProofs, 1);
  EXPECT_GE(exactProofsSeveralTypes, 1);  // the per-robot closure row is exercised
}

// ---------------------------------------------------------------------------------------
// The registry's guard.

/// Claims an optimum with a bound, whatever the problem.
class Boastful final : public Solver {
 public:
  explicit Boastful(bool optIn) : optIn_(optIn) {}
  [[nodiscard]] std::string_view name() const override { return "boastful"; }
  [[nodiscard]] bool provesUnderMinSuccess() const override { return optIn_; }
  SolveResult solve(const Problem& problem, const Termination&, const ProgressFn&) override {
    SolveResult r;
    r.status = SolveStatus::Optimal;
    r.figures = computeFigures(problem, r.solution);
    r.bound = SolutionBound{};
    return r;
  }

 private:
  bool optIn_;
};

TEST(MinSuccess, TheGuardDropsProofsThatIgnoreTheFloor) {
  Problem p = cheapOrReliable();
  auto guarded = guardMinSuccess(std::make_unique<Boastful>(false));
  EXPECT_EQ(guarded->solve(p, Termination{}).status, SolveStatus::Optimal);  // no floor: untouched
  EXPECT_TRUE(guarded->solve(p, Termination{}).bound);
  p.task.minSuccess = 0.5;
  const SolveResult r = guarded->solve(p, Termination{});
  EXPECT_EQ(r.status, SolveStatus::Feasible);
  EXPECT_FALSE(r.bound);
  EXPECT_TRUE(r.stats.extra["bound_ignores_min_success"].get<bool>());
  const SolveResult kept = guardMinSuccess(std::make_unique<Boastful>(true))->solve(p, Termination{});
  EXPECT_EQ(kept.status, SolveStatus::Optimal);
  EXPECT_TRUE(kept.bound);
  // Who opts in: the exact solver and what is built on it; not the heuristics.
  for (const char* name : {"exact", "hybrid"}) EXPECT_TRUE(makeSolver(name)->provesUnderMinSuccess()) << name;
  for (const char* name : {"ca", "ra", "sensors", "el", "eca", "eca2", "eca3"})
    EXPECT_FALSE(makeSolver(name)->provesUnderMinSuccess()) << name;
}

TEST(MinSuccess, ExactProvesTheOptimumWhenReliableFlowsJoinIntoAnUnreliableClosure) {
  // Two required types, each reliable by itself, together below the floor: only the
  // per-robot row on the union's log-estimates sees it.
  const auto parsed = parseTeamText(R"(
info_types:
  f1: {about: self}
  f4: {about: self}
schemas:
  - {name: a, kind: perceptual, output: f1, cost: 1, success: 0.9}
  - {name: b, kind: perceptual, output: f4, cost: 1, success: 0.9}
  - {name: a_sure, kind: perceptual, output: f1, cost: 2, success: 1}
  - {name: b_sure, kind: perceptual, output: f4, cost: 2.5, success: 1}
robots:
  - {id: r1}
)",
                                    "two.yaml");
  Problem p{parsed.team, parseTaskText("requires: [f1, f4]\nmin_success: 0.85\n", "task.yaml", parsed.team)};
  const SolveResult r = makeSolver("exact")->solve(p, Termination{}.timeLimit(30));
  ASSERT_TRUE(validate(p, r.solution).valid());
  // a + b: 0.81 < 0.85 (cost 2); a_sure + b: 0.9 (cost 3); a + b_sure: 0.9 (cost 3.5);
  // a_sure + b_sure: 1 (cost 4.5). The optimum is a_sure + b at 3, and it is proven.
  const auto brute = test::bruteForceOptimum(p, false);
  ASSERT_TRUE(brute.exhausted);
  EXPECT_NEAR(brute.figures.cost, 3.0, 1e-12);
  EXPECT_EQ(brute.figures.assigned.size(), 1u);
  EXPECT_EQ(r.status, SolveStatus::Optimal);
  EXPECT_EQ(r.figures.assigned, std::vector<RobotId>{0});
  EXPECT_NEAR(r.figures.cost, 3.0, 1e-12);
  EXPECT_NEAR(r.figures.successProbability, 0.9, 1e-12);
  ASSERT_TRUE(r.bound && r.bound->costLower);
  EXPECT_NEAR(*r.bound->costLower, 3.0, 1e-9);
  // Raised to 0.95, only a_sure + b_sure (1.0) serves r1.
  p.task.minSuccess = 0.95;
  const SolveResult sure = makeSolver("exact")->solve(p, Termination{}.timeLimit(30));
  EXPECT_EQ(sure.status, SolveStatus::Optimal);
  EXPECT_NEAR(sure.figures.cost, 4.5, 1e-12);
  EXPECT_EQ(compareSolutions(sure.figures, test::bruteForceOptimum(p, false).figures), 0);
}

}  // namespace
}  // namespace sbcorla
