// The registry is the one source of solver knowledge: a solver added here, in the test
// alone (struct, table, class, one registration), runs through the command, the portfolio
// and the experiment runner, which know it only by what its entry declares.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/study.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/solution_file.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

/// The toy's parameters: RA's orderings and seed, and a weight that only its range checks.
struct ToyParams {
  std::uint64_t seed = 1;
  std::uint64_t trials = 3;
  double weight = 0.5;
};

const ParamTable<ToyParams>& toyTable() {
  static const ParamTable<ToyParams> table = [] {
    ParamTable<ToyParams> t("toy");
    t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "random seed");
    t.add("trials", SBCORLA_FIELD(trials), atLeast<std::uint64_t>(1), "RA orderings");
    t.add("weight", SBCORLA_FIELD(weight), between(0.0, 1.0), "a weight no search reads", "toy weight");
    return t;
  }();
  return table;
}

/// What every toy built so far was given, in order.
std::vector<ToyParams>& toysBuilt() {
  static std::vector<ToyParams> built;
  return built;
}

/// A search of its own: RA with the toy's orderings and seed, reached through the registry.
class ToySolver final : public Solver {
 public:
  explicit ToySolver(ToyParams p) : p_(p) { toysBuilt().push_back(p); }
  [[nodiscard]] std::string_view name() const override { return "toy"; }
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) override {
    SolveResult r = makeSolver("ra", {{"seed", p_.seed}, {"trials", p_.trials}})->solve(problem, termination, progress);
    r.stats.extra["toy_weight"] = p_.weight;
    return r;
  }

 private:
  ToyParams p_;
};

void registerToy() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerSolver(makeSolverEntry("toy", "A test's own solver: RA under another name", toyTable(),
                                   [](const ToyParams& p) { return std::make_unique<ToySolver>(p); },
                                   {.seeded = true}));
  });
}

Problem dissertation() {
  const auto dir = test::sourceDir() / "examples" / "dissertation";
  return readProblem(dir / "team.yaml", dir / "task.yaml");
}

int runCommand(std::vector<std::string> args) {
  args.insert(args.begin(), "sbcorla");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return cli::runCli(static_cast<int>(argv.size()), argv.data());
}

TEST(Registry, BuiltInCapabilitiesAgreeWithTheirParameters) {
  for (const SolverEntry& e : solverRegistry()) {
    EXPECT_EQ(e.can.seeded, e.accepts("seed")) << e.name;
    EXPECT_EQ(e.can.startable, e.accepts("start")) << e.name;
    EXPECT_NE(e.can.portfolio, e.can.portfolioMember) << e.name << ": a portfolio is never a member";
  }
  EXPECT_TRUE(findSolver("exact")->can.provesBounds);
  EXPECT_FALSE(findSolver("ca")->can.provesBounds);
  EXPECT_TRUE(findSolver("el")->can.reportsGenerations);
  EXPECT_EQ(solversWith(&SolverCapabilities::recordsChunkUse), "eca, era, eca2, eca3");
}

TEST(Registry, RefusesATakenNameAndCapabilitiesItsTableContradicts) {
  registerToy();
  const auto build = [](const ToyParams& p) { return std::make_unique<ToySolver>(p); };
  EXPECT_THROW(registerSolver(makeSolverEntry("toy", "again", toyTable(), build, {.seeded = true})),
               std::invalid_argument);
  EXPECT_THROW(registerSolver(makeSolverEntry("toy.2", "dotted", toyTable(), build, {.seeded = true})),
               std::invalid_argument);
  EXPECT_THROW(registerSolver(makeSolverEntry("toy2", "seed undeclared", toyTable(), build)), std::logic_error);
  EXPECT_THROW(registerSolver(makeSolverEntry("toy3", "start without one", toyTable(), build,
                                              {.seeded = true, .startable = true})),
               std::logic_error);
  EXPECT_EQ(findSolver("toy2"), nullptr);
}

TEST(Registry, AToySolverRunsThroughTheCommand) {
  registerToy();
  const test::TempDir dir;
  const auto ex = test::sourceDir() / "examples" / "dissertation";
  const std::string out = (dir.path() / "toy.json").string();
  ASSERT_EQ(runCommand({"solve", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(), "--algo",
                        "toy", "--seed", "4", "--set", "trials=7", "--out", out}),
            cli::kOk);
  const Problem p = dissertation();
  const SolutionDocument doc = readSolutionFile(out);
  EXPECT_EQ(doc.algorithm, "toy");
  EXPECT_TRUE(validate(p, readStartSolution(p, out)).valid());
  ASSERT_FALSE(toysBuilt().empty());
  EXPECT_EQ(toysBuilt().back().seed, 4U);
  EXPECT_EQ(toysBuilt().back().trials, 7U);
  // Its table checks what the command is given; the command names the parameter.
  EXPECT_EQ(runCommand({"solve", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(), "--algo",
                        "toy", "--set", "weight=1.5", "--out", out}),
            cli::kBadInput);
  // EL's generated flags are refused for it, as for every solver without those keys.
  EXPECT_EQ(runCommand({"solve", "--team", (ex / "team.yaml").string(), "--task", (ex / "task.yaml").string(), "--algo",
                        "toy", "-p", "10", "--out", out}),
            cli::kBadInput);
}

TEST(Registry, APortfolioPassesMembersTheirOwnParameters) {
  registerToy();
  const Problem p = dissertation();
  toysBuilt().clear();
  const auto hybrid =
      makeSolver("hybrid", {{"members", {"ca", "toy"}}, {"seed", 9}, {"toy.trials", 11}, {"toy.weight", 0.25}});
  const SolveResult r = hybrid->solve(p, Termination{});
  // Built once when the portfolio checks its members' parameters, once to run.
  ASSERT_EQ(toysBuilt().size(), 2U);
  EXPECT_EQ(toysBuilt()[1].seed, 9U) << "the portfolio's seed";
  EXPECT_EQ(toysBuilt()[1].trials, 11U) << "toy.trials";
  EXPECT_EQ(toysBuilt()[1].weight, 0.25);
  EXPECT_TRUE(r.stats.extra["members"].contains("toy"));
  EXPECT_TRUE(validate(p, r.solution).valid());
  // A member's key it does not have, a member not in the list, a range broken: refused.
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"ca", "toy"}}, {"toy.depth", 1}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"ca"}}, {"toy.trials", 2}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"ca", "toy"}}, {"toy.weight", 2.0}}), std::invalid_argument);
  EXPECT_THROW(makeSolver("hybrid", {{"members", {"hybrid"}}}), std::invalid_argument);
  // The text of `--set NAME.KEY=VALUE` is read as the member's table reads it.
  EXPECT_EQ(settingValue(*findSolver("hybrid"), "ra.unserved_first", "0.3"), nlohmann::json(0.3));
  EXPECT_TRUE(findSolver("hybrid")->accepts("ra.unserved_first"));
  EXPECT_FALSE(findSolver("hybrid")->accepts("ra.no_such_key"));
  EXPECT_FALSE(findSolver("ra")->accepts("ca.trials")) << "only a portfolio takes NAME.KEY";
}

TEST(Registry, RaInThePortfolioGetsItsOwnParameter) {
  const Problem p = dissertation();
  // unserved_first is RA's: given as ra.KEY it reaches RA, which reports what it did with it.
  const SolveResult r =
      makeSolver("hybrid", {{"members", {"ra"}}, {"ra.unserved_first", 0.0}, {"ra.trials", 20}})->solve(p, {});
  EXPECT_EQ(r.stats.extra["members"]["ra"]["status"], "feasible");
  const SolveResult direct = makeSolver("ra", {{"unserved_first", 0.0}, {"trials", 20}})->solve(p, {});
  EXPECT_EQ(r.figures.cost, direct.figures.cost);
  EXPECT_EQ(r.figures.assigned, direct.figures.assigned);
}

TEST(Registry, AToySolverRunsThroughTheExperimentRunner) {
  registerToy();
  const Study study = parseStudy(
      "study: toy\ndescription: a toy\nquick:\n  - kind: solve\n    apps: [A]\n    robots: [5]\n    seeds: [2]\n"
      "    algorithms: [toy, ca]\n    params: {trials: 2}\n    time_limit: 5\n",
      "toy.yaml", "quick");
  ASSERT_EQ(study.runs.size(), 2U);
  std::atomic<bool> stop{false};
  const test::TempDir dir;
  const RunRecord rec = executeRun(study.runs[0], {&stop, nullptr, dir.path(), dir.path()});
  EXPECT_EQ(rec.spec.algorithm, "toy");
  EXPECT_TRUE(rec.valid) << rec.note;
  EXPECT_NE(rec.status, "error") << rec.note;
  EXPECT_EQ(toysBuilt().back().seed, 2U) << "a seeded solver gets the run's seed";
  EXPECT_EQ(toysBuilt().back().trials, 2U);
}

}  // namespace
}  // namespace sbcorla
