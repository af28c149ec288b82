// sbcorla tune: tune files, the halving schedule, the candidates, scoring and importance,
// resuming, and the command end to end on tiny teams.

#include <atomic>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/experiment/csv_log.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/study.hpp"
#include "sbcorla/experiment/tune.hpp"
#include "sbcorla/experiment/tune_report.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/util/random.hpp"
#include "support/paths.hpp"

namespace sbcorla {
namespace {

using ::testing::HasSubstr;

// EL at a tiny population for few generations on 5-robot teams: each run a few tens of ms.
const char* const kTinyTune = R"(tune: tiny
description: the CI tune
quick:
  apps: [A]
  robots: [5]
  seeds: [1, 2]
  time_limit: 2
  candidates: 4
  eta: 2
  tune_seed: 7
  params: {population: 16, generations: 4}
  search:
    crossover_rate: {min: 0.2, max: 1}
    mutation_rate: {min: 0.001, max: 0.2, log: true}
    fitness_proportionate: [true, false]
  test: {robots: [5], seeds: [11]}
full:
  apps: [A, B]
  robots: [5]
  seeds: [1]
)";

TuneSpec tiny() { return parseTuneSpec(kTinyTune, "tiny.yaml", "quick"); }

/// The message of the InputError that parsing `variant` of `text` throws.
std::string parseError(const std::string& body, int* line = nullptr) {
  try {
    (void)parseTuneSpec("tune: bad\nquick:\n" + body, "bad.yaml", "quick");
  } catch (const InputError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  return "(no error)";
}

const std::string kTeams = "  apps: [A]\n  robots: [5]\n  seeds: [1, 2]\n";

TEST(TuneSpec, ReadsTheTinyFile) {
  const TuneSpec s = tiny();
  EXPECT_EQ(s.name, "tiny");
  ASSERT_EQ(s.space.size(), 3u);
  EXPECT_EQ(s.space[0].key, "crossover_rate");
  EXPECT_TRUE(s.space[1].log);
  EXPECT_EQ(s.space[2].kind, ParamDomain::Kind::Choice);
  EXPECT_EQ(s.fixed, (nlohmann::json{{"generations", 4}, {"population", 16}}));
  EXPECT_EQ(s.test.seeds, (std::vector<std::uint64_t>{11}));
  EXPECT_DOUBLE_EQ(s.test.timeLimit, 2);  // the training one when not given
  const TuneSpec full = parseTuneSpec(kTinyTune, "tiny.yaml", "full");
  EXPECT_EQ(full.space.size(), defaultTuneSpace().size());
  EXPECT_TRUE(full.test.seeds.empty());
}

TEST(TuneSpec, DefaultSpaceIsValidOnElsTable) {
  for (const ParamDomain& d : defaultTuneSpace()) {
    if (d.kind == ParamDomain::Kind::Choice) continue;
    for (double v : {d.low, d.high}) {
      const nlohmann::json j = d.integer ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v);
      EXPECT_NO_THROW((void)elParamsFromJson({{d.key, j}})) << d.key;
    }
  }
}

TEST(TuneSpec, RejectsBadFilesWithTheirLine) {
  int line = 0;
  EXPECT_THAT(parseError(kTeams + "  cadidates: 3\n", &line), HasSubstr("cadidates"));
  EXPECT_EQ(line, 6);
  EXPECT_THAT(parseError(kTeams + "  search:\n    popsize: {min: 1, max: 2}\n", &line),
              HasSubstr("search: 'popsize' is not a parameter of EL"));
  EXPECT_EQ(line, 7);
  EXPECT_THAT(parseError(kTeams + "  search:\n    crossover_rate: {min: 0.1, max: 1.5}\n", &line),
              HasSubstr("crossover rate (-r) must be in [0, 1], got 1.5"));
  EXPECT_EQ(line, 7);
  EXPECT_THAT(parseError(kTeams + "  search:\n    crossover_rate: {min: 0.9, max: 0.5}\n"),
              HasSubstr("min (0.9) must be below max (0.5)"));
  EXPECT_THAT(parseError(kTeams + "  search:\n    population: {min: 10.5, max: 50}\n"), HasSubstr("integer"));
  EXPECT_THAT(parseError(kTeams + "  search:\n    fitness_proportionate: {min: 0, max: 1}\n"),
              HasSubstr("fitness_proportionate is a boolean: list its values"));
  EXPECT_THAT(parseError(kTeams + "  search:\n    mutation_rate: {min: 0, max: 0.1, log: true}\n"),
              HasSubstr("log needs min > 0"));
  EXPECT_THAT(parseError(kTeams + "  search:\n    tournament_rate: [0.5]\n"), HasSubstr("at least two values"));
  EXPECT_THAT(parseError(kTeams + "  search:\n    tournament_rate: [0.5, 0.5]\n"), HasSubstr("listed twice"));
  EXPECT_THAT(parseError(kTeams + "  params: {threads: 2}\n"), HasSubstr("threads is set by the runner"));
  EXPECT_THAT(parseError(kTeams + "  params: {seed: 2}\n"), HasSubstr("seed is the team's"));
  EXPECT_THAT(parseError(kTeams + "  params: {population: 1}\n"), HasSubstr("population (-p) must be >= 2, got 1"));
  EXPECT_THAT(parseError(kTeams + "  params: {population: 100}\n"), HasSubstr("searched by the default space"));
  EXPECT_THAT(parseError(kTeams + "  params: {generations: 5}\n  search:\n    generations: {min: 1, max: 9}\n"),
              HasSubstr("also fixed under params"));
  EXPECT_THAT(parseError(kTeams + "  eta: 1\n", &line), HasSubstr("eta must be between 2 and 100, got 1"));
  EXPECT_EQ(line, 6);
  EXPECT_THAT(parseError(kTeams + "  candidates: 1\n"), HasSubstr("candidates must be between 2"));
  EXPECT_THAT(parseError(kTeams + "  test: {robots: [5], seeds: [3, 2]}\n"),
              HasSubstr("test: seed 2 is a training seed"));
  EXPECT_THAT(parseError(kTeams + "  test: {robots: [5], seeds: [3], limit: 2}\n"), HasSubstr("limit"));
  EXPECT_THAT(parseError("  apps: [E]\n  robots: [5]\n  seeds: [1]\n"), HasSubstr("'E' is not an application"));
  EXPECT_THAT(parseError("  apps: [A]\n  robots: [5]\n"), HasSubstr("'seeds' is required"));
  EXPECT_THAT(parseError("  apps: [A]\n  robots: [5]\n  seeds: [1, 1]\n"), HasSubstr("1 is listed twice"));
  EXPECT_THAT(parseError(kTeams + "  time_limit: 0\n"), HasSubstr("time_limit must be > 0"));
  EXPECT_THROW((void)parseTuneSpec(kTinyTune, "tiny.yaml", "medium"), InputError);
  EXPECT_THROW(
      {
        try {
          (void)parseTuneSpec("study: costs\nquick: []\n", "costs.yaml", "quick");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("this is a study (key 'study'): run it with `sbcorla experiment"));
          throw;
        }
      },
      InputError);
  EXPECT_EQ(parseError(kTeams), "(no error)");
  EXPECT_THAT(parseError(kTeams + "  eta: 0\n"), HasSubstr("bad.yaml:6:"));
}

TEST(TuneSchedule, HalvesAsWorkedByHand) {
  const auto pairs = [](const std::vector<TuneRound>& s) {
    std::vector<std::pair<int, std::size_t>> out;
    for (const TuneRound& r : s) out.emplace_back(r.candidates, r.seeds);
    return out;
  };
  using P = std::vector<std::pair<int, std::size_t>>;
  // 8 -> 4 -> 2 (at most eta left), on 1, 2, 4 of 4 seeds.
  EXPECT_EQ(pairs(halvingSchedule(8, 2, 0, 4)), (P{{8, 1}, {4, 2}, {2, 4}}));
  // ceil(10/3) = 4, ceil(4/3) = 2; seeds 9/9, 9/3, 9.
  EXPECT_EQ(pairs(halvingSchedule(10, 3, 0, 9)), (P{{10, 1}, {4, 3}, {2, 9}}));
  EXPECT_EQ(pairs(halvingSchedule(27, 3, 0, 9)), (P{{27, 1}, {9, 3}, {3, 9}}));
  // Two rounds asked for, 3 seeds: ceil(3/2) = 2 then 3.
  EXPECT_EQ(pairs(halvingSchedule(8, 2, 2, 3)), (P{{8, 2}, {4, 3}}));
  // Fewer seeds than rounds: the early rounds share the one seed.
  EXPECT_EQ(pairs(halvingSchedule(16, 2, 0, 2)), (P{{16, 1}, {8, 1}, {4, 1}, {2, 2}}));
  EXPECT_EQ(pairs(halvingSchedule(2, 2, 0, 5)), (P{{2, 5}}));
  EXPECT_THROW((void)halvingSchedule(8, 1, 0, 4), std::invalid_argument);
}

TEST(TuneCandidates, DefaultsFirstAndAFunctionOfTheSeedAlone) {
  TuneSpec s = tiny();
  s.candidates = 12;
  const auto a = sampleCandidates(s), b = sampleCandidates(s);
  ASSERT_EQ(a.size(), 12u);
  EXPECT_EQ(a[0].params, s.fixed);  // Table A.3's defaults, with the fixed parameters
  std::set<std::string> distinct;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].params, b[i].params);
    EXPECT_EQ(a[i].id, static_cast<int>(i));
    distinct.insert(a[i].params.dump());
    if (i == 0) continue;
    const double x = a[i].params["crossover_rate"].get<double>(), m = a[i].params["mutation_rate"].get<double>();
    EXPECT_GE(x, 0.2);
    EXPECT_LE(x, 1.0);
    EXPECT_GE(m, 0.001);
    EXPECT_LE(m, 0.2);
    EXPECT_TRUE(a[i].params["fitness_proportionate"].is_boolean());
    EXPECT_EQ(a[i].params["population"], 16);
  }
  EXPECT_EQ(distinct.size(), a.size());
  s.tuneSeed = 8;
  EXPECT_NE(sampleCandidates(s)[1].params, a[1].params);
  // Integers stay integers.
  TuneSpec p = tiny();
  p.space = {defaultTuneSpace()[0]};
  p.fixed = nlohmann::json::object();
  for (const TuneCandidate& c : sampleCandidates(p))
    EXPECT_TRUE(c.id == 0 || c.params["population"].is_number_integer());
}

/// A stand-in for EL: the cost is a function of the settings and the team, so that the
/// tuning's choice is known; mutation_rate above 0.1 leaves a robot unserved. It stops
/// (cancelled) once `budget` runs are written, counting down across calls.
StudySummary fakeExecutor(const Study& study, CsvLog& log, const RunnerOptions& options, std::size_t& budget) {
  StudySummary s;
  s.progress.total = study.runs.size();
  for (const RunSpec* r : pendingRuns(study, readCsv(log.file()).rows)) {
    if (budget == 0) {
      s.cancelled = true;
      return s;
    }
    --budget;
    RunRecord rec;
    rec.spec = *r;
    const double x = r->params.value("crossover_rate", 0.6), m = r->params.value("mutation_rate", 0.005);
    rec.status = "feasible";
    rec.valid = true;
    rec.assigned = static_cast<std::size_t>(r->robots) - (m > 0.1 ? 1 : 0);
    rec.complete = m <= 0.1;
    rec.cost = 10 + 20 * std::abs(x - 0.35) + static_cast<double>(r->seed % 3) + r->robots;
    rec.totalSeconds = 0.01 * x;
    log.append(rec.cells());
    ++s.progress.done;
    if (options.progress) options.progress(s.progress);
  }
  return s;
}

TEST(Tune, FakeExecutorPicksTheKnownBestNeverWorseThanTheDefaults) {
  const test::TempDir dir;
  TuneSpec s = tiny();
  s.candidates = 8;
  s.train.seeds = {1, 2, 3, 4};
  CsvLog log(dir.path() / "t.csv", recordColumns());
  std::vector<std::size_t> pendingPerRound;
  TuneHooks hooks;
  hooks.phaseStarted = [&](const std::string&, const Study& p, std::size_t) {
    pendingPerRound.push_back(p.runs.size());
  };
  std::size_t unlimited = SIZE_MAX;
  const StudyExecutor exec = [&](const Study& st, CsvLog& l, const RunnerOptions& o) {
    return fakeExecutor(st, l, o, unlimited);
  };
  const TuneResult r = tune(s, log, {}, exec, hooks);
  ASSERT_FALSE(r.cancelled);
  ASSERT_EQ(r.apps.size(), 1u);
  const TuneAppResult& a = r.apps[0];
  ASSERT_EQ(a.rounds.size(), 3u);  // 8 x 1 seed, 4 x 2, 2 x 4
  EXPECT_EQ(a.rounds[0].scores.size(), 8u);
  EXPECT_EQ(a.rounds[0].seeds, 1u);
  EXPECT_EQ(a.rounds[2].seeds, 4u);
  for (const TuneRoundResult& round : a.rounds) {
    bool defaults = false;
    for (const CandidateScore& c : round.scores) defaults |= c.candidate == 0;
    EXPECT_TRUE(defaults);  // the defaults run every round
  }
  EXPECT_LE(a.bestScore.meanRank, a.defaultScore.meanRank);
  EXPECT_LE(a.bestScore.meanUnserved, a.defaultScore.meanUnserved);
  // Round 1: 8 runs; round 2: 4-5 candidates on 2 seeds, those on seed 1 already done; then
  // the test: defaults and best on one team.
  ASSERT_EQ(pendingPerRound.size(), 4u);
  EXPECT_EQ(pendingPerRound[0], 8u);
  EXPECT_LE(pendingPerRound[1], 5u);
  EXPECT_EQ(pendingPerRound[3], 2u);
  // The chosen one is the candidate nearest crossover 0.35 among those with mutation <= 0.1
  // that reached the last round.
  const auto& last = a.rounds.back().scores;
  double bestGap = 1e9;
  for (const CandidateScore& c : last) {
    const nlohmann::json& p = r.candidates[static_cast<std::size_t>(c.candidate)].params;
    if (p.value("mutation_rate", 0.005) <= 0.1)
      bestGap = std::min(bestGap, std::abs(p.value("crossover_rate", 0.6) - 0.35));
  }
  const nlohmann::json& chosen = r.candidates[static_cast<std::size_t>(a.best)].params;
  EXPECT_DOUBLE_EQ(std::abs(chosen.value("crossover_rate", 0.6) - 0.35), bestGap);
  ASSERT_TRUE(a.test);
  EXPECT_EQ(a.test->teams, 1u);
  // The generated comparison study has the tune's own test runs: all done in its CSV.
  const Study cmp = parseStudy(comparisonStudyYaml(s, r, "sbcorla tune --study tiny.yaml"), "cmp.yaml", "quick");
  EXPECT_EQ(cmp.runs.size(), 2u);
  EXPECT_TRUE(pendingRuns(cmp, readCsv(dir.path() / "t.csv").rows).empty());
}

TEST(Tune, ResumingAfterAnInterruptionGivesTheSameResult) {
  const test::TempDir dir;
  TuneSpec s = tiny();
  s.candidates = 8;
  s.train.seeds = {1, 2, 3, 4};
  std::size_t unlimited = SIZE_MAX;
  const StudyExecutor whole = [&](const Study& st, CsvLog& l, const RunnerOptions& o) {
    return fakeExecutor(st, l, o, unlimited);
  };
  nlohmann::json once;
  std::size_t rowsOnce = 0;
  {
    CsvLog log(dir.path() / "once.csv", recordColumns());
    once = tuneReportJson(s, tune(s, log, {}, whole));
    rowsOnce = readCsv(dir.path() / "once.csv").rows.size();
  }
  ASSERT_GT(rowsOnce, 12u);
  for (std::size_t stop : {std::size_t{0}, std::size_t{3}, std::size_t{11}, rowsOnce - 1}) {
    const auto file = dir.path() / fmt::format("twice-{}.csv", stop);
    std::atomic<bool> cancel{false};
    RunnerOptions o;
    o.cancel = &cancel;
    {
      CsvLog log(file, recordColumns());
      std::size_t budget = stop;
      const StudyExecutor interrupted = [&](const Study& st, CsvLog& l, const RunnerOptions& opt) {
        StudySummary sum = fakeExecutor(st, l, opt, budget);
        if (sum.cancelled) cancel = true;
        return sum;
      };
      EXPECT_TRUE(tune(s, log, o, interrupted).cancelled) << stop;
    }
    CsvLog log(file, recordColumns());
    EXPECT_EQ(tuneReportJson(s, tune(s, log, {}, whole)), once) << stop;
    EXPECT_EQ(readCsv(file).rows.size(), rowsOnce) << stop;  // nothing run twice
  }
}

TEST(Tune, RealElSameResultWhateverTheJobs) {
  const test::TempDir dir;
  const TuneSpec s = tiny();
  nlohmann::json first;
  for (unsigned jobs : {1u, 2u}) {
    CsvLog log(dir.path() / fmt::format("j{}.csv", jobs), recordColumns());
    RunnerOptions o;
    o.jobs = jobs;
    const TuneResult r = tune(s, log, o, runStudy);
    ASSERT_FALSE(r.cancelled);
    EXPECT_EQ(r.invalid, 0u);
    ASSERT_EQ(r.apps.size(), 1u);
    EXPECT_EQ(r.candidates[0].params, s.fixed);
    EXPECT_LE(r.apps[0].bestScore.meanRank, r.apps[0].defaultScore.meanRank);
    nlohmann::json j = tuneReportJson(s, r);
    for (auto& [app, v] : j["apps"].items()) {
      // Times differ from one run to the next; everything else must not.
      v.erase("test");
      v["train"]["best"].erase("mean_seconds");
      v["train"]["defaults"].erase("mean_seconds");
      v["train"]["comparison"].erase("default_seconds");
      v["train"]["comparison"].erase("tuned_seconds");
      for (auto& round : v["rounds"])
        for (auto& sc : round["scores"]) sc.erase("mean_seconds");
    }
    if (jobs == 1)
      first = j;
    else
      EXPECT_EQ(j, first);
  }
}

TEST(TuneImportance, TheParameterThatDecidesRanksFirst) {
  std::vector<ParamDomain> space = {defaultTuneSpace()[3], defaultTuneSpace()[1], defaultTuneSpace()[5],
                                    defaultTuneSpace()[0]};  // crossover, connect, selection, population
  Rng rng(3);
  std::vector<nlohmann::json> params;
  std::vector<double> scores;
  for (int i = 0; i < 40; ++i) {
    nlohmann::json p = {{"crossover_rate", rng.uniform()},
                        {"connect_rate", 0.1 + 0.9 * rng.uniform()},
                        {"fitness_proportionate", rng.chance(0.5)},
                        {"population", 50 + static_cast<int>(rng.below(950))}};
    scores.push_back(5 * p["connect_rate"].get<double>());  // connect_rate alone decides
    params.push_back(std::move(p));
  }
  const auto imp = parameterImportance(space, params, scores);
  ASSERT_EQ(imp.size(), 4u);
  EXPECT_EQ(imp[0].key, "connect_rate");
  EXPECT_GT(imp[0].spread, 0.5);
  ASSERT_TRUE(imp[0].spearman);
  EXPECT_NEAR(*imp[0].spearman, 1.0, 1e-9);
  EXPECT_EQ(imp[0].bins.size(), 4u);
  for (std::size_t i = 1; i < imp.size(); ++i) EXPECT_LT(imp[i].spread, imp[0].spread / 2) << imp[i].key;
  // The defaults (no searched key) count with the table's values.
  params.push_back(nlohmann::json::object());
  scores.push_back(0);
  EXPECT_EQ(parameterImportance(space, params, scores)[0].key, "connect_rate");
}

TEST(TuneScore, IncompleteRanksBelowCompleteAndTiesShare) {
  const RunOutcome cheapIncomplete{1, 1.0, 0, false}, dearComplete{0, 50.0, 0, true}, same{0, 50.0, 9, true};
  EXPECT_TRUE(betterOutcome(dearComplete, cheapIncomplete));
  EXPECT_FALSE(betterOutcome(same, dearComplete));
  const auto s = rankCandidates({0, 1, 2}, {{dearComplete}, {cheapIncomplete}, {same}});
  EXPECT_DOUBLE_EQ(s[0].meanRank, 1.5);
  EXPECT_DOUBLE_EQ(s[2].meanRank, 1.5);
  EXPECT_DOUBLE_EQ(s[1].meanRank, 3);
  EXPECT_TRUE(betterScore(s[0], s[2]));  // a tie goes to the lower id: the defaults
}

TEST(TuneCli, HelpDryRunBadFileAndATinyRun) {
  const test::TempDir dir;
  const auto help = test::runCli({"tune", "--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_THAT(help.out, HasSubstr("successive halving"));
  const auto bad = dir.write("bad.yaml", "tune: bad\nquick:\n" + kTeams + "  eta: 0\n");
  const auto b = test::runCli({"tune", "--study", bad.string(), "--out", (dir.path() / "b.csv").string()});
  EXPECT_EQ(b.exitCode, 2);
  EXPECT_THAT(b.err, HasSubstr("bad.yaml:6:"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "b.csv"));
  const auto file = dir.write("tiny.yaml", kTinyTune);
  const auto dry =
      test::runCli({"tune", "--study", file.string(), "--dry-run", "--out", (dir.path() / "t.csv").string()});
  EXPECT_EQ(dry.exitCode, 0) << dry.err;
  EXPECT_THAT(dry.out, HasSubstr("candidate 0: Table A.3's defaults"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "t.csv"));
  const auto run =
      test::runCli({"tune", "--study", file.string(), "--out", (dir.path() / "t.csv").string(), "--jobs", "2"});
  ASSERT_EQ(run.exitCode, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("importance"));
  for (const char* f : {"t.csv", "t-best.yaml", "t-report.json", "t-summary.txt", "t-study.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / f)) << f;
  EXPECT_THAT(test::readText(dir.path() / "t-best.yaml"), HasSubstr("params: {"));
  // A rerun runs nothing and says the same.
  const auto again = test::runCli({"tune", "--study", file.string(), "--out", (dir.path() / "t.csv").string()});
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("0 runs this time"));
  const Study cmp = loadStudy(dir.path() / "t-study.yaml", "full");
  EXPECT_TRUE(pendingRuns(cmp, readCsv(dir.path() / "t.csv").rows).empty());
  // The best settings' `set` flags are what `solve --algo el` takes.
  const nlohmann::json report = nlohmann::json::parse(test::readText(dir.path() / "t-report.json"));
  ASSERT_EQ(
      test::runCli({"generate", "--app", "A", "--robots", "5", "--seed", "99", "--out", (dir.path() / "team").string()})
          .exitCode,
      0);
  std::vector<std::string> solve{"solve",
                                 "--team",
                                 (dir.path() / "team" / "team.yaml").string(),
                                 "--task",
                                 (dir.path() / "team" / "task.yaml").string(),
                                 "--algo",
                                 "el",
                                 "--out",
                                 (dir.path() / "sol.json").string()};
  std::istringstream flags(report["apps"]["A"]["set"].get<std::string>());
  for (std::string word; flags >> word;) solve.push_back(word);
  const auto solved = test::runCli(solve);
  EXPECT_EQ(solved.exitCode, 0) << solved.err;
}

}  // namespace
}  // namespace sbcorla
