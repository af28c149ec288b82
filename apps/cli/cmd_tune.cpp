// sbcorla tune: successive halving over EL's parameters per application, on the study runner,
// into one resumable CSV; writes the best settings, the report and the comparison study.

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "rank_service.hpp"
#include "sbcorla/cluster/distributed_study.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/tune.hpp"
#include "sbcorla/experiment/tune_report.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "study_progress.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

struct TuneOptions {
  std::string study, variant = "quick", out;
  unsigned jobs = 0;
  bool dryRun = false;
};

/// The outputs, named after the CSV: NAME-VARIANT.csv beside NAME-VARIANT-best.yaml, ...
struct TuneFiles {
  std::filesystem::path csv, best, report, summary, study;
  explicit TuneFiles(const std::filesystem::path& log) : csv(log) {
    const std::filesystem::path stem = log.parent_path() / log.stem();
    best = stem.string() + "-best.yaml";
    report = stem.string() + "-report.json";
    summary = stem.string() + "-summary.txt";
    study = stem.string() + "-study.yaml";
  }
};

/// As `experiment`'s --out: read back to resume, so a regular file or none yet, in a
/// writable directory (created when missing); the other outputs beside it likewise.
void planFiles(FilePlan& plan, const TuneFiles& f) {
  struct stat st {};
  if (::stat(f.csv.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
    throw InputError(
        f.csv.string(), 0, 0,
        "--out must be a regular file (the CSV is read back to resume the tune), got " + fileKind(st.st_mode));
  const std::filesystem::path dir = f.csv.has_parent_path() ? f.csv.parent_path() : std::filesystem::path(".");
  if (plan.directory("--out's directory", dir.string()).empty()) {
    plan.output("--out", f.csv.string());
    for (const auto* p : {&f.best, &f.report, &f.summary, &f.study}) plan.output("--out (beside it)", p->string());
  }
}

void printPlan(const TuneSpec& spec) {
  const std::vector<TuneCandidate> candidates = sampleCandidates(spec);
  const std::vector<TuneRound> schedule =
      halvingSchedule(static_cast<int>(candidates.size()), spec.eta, spec.rounds, spec.train.seeds.size());
  fmt::print("tune {} ({}): applications", spec.name, spec.variant);
  for (Application a : spec.apps) fmt::print(" {}", applicationInfo(a).letter);
  fmt::print(", {} team sizes, EL {} s a run\n", spec.train.robots.size(), formatSeconds(spec.train.timeLimit));
  for (std::size_t r = 0; r < schedule.size(); ++r)
    fmt::print("round {}: {} candidates (+ the defaults if dropped) x {} seeds x {} sizes, per application\n", r + 1,
               schedule[r].candidates, schedule[r].seeds, spec.train.robots.size());
  if (!spec.test.seeds.empty())
    fmt::print("test: the best and the defaults x {} seeds x {} sizes, {} s a run\n", spec.test.seeds.size(),
               spec.test.robots.size(), formatSeconds(spec.test.timeLimit));
  for (const TuneCandidate& c : candidates)
    fmt::print("candidate {}: {}\n", c.id,
               c.id == 0 ? "Table A.3's defaults" + (c.params.empty() ? "" : " with " + setFlags(c.params))
                         : setFlags(c.params));
}

int runTune(const TuneOptions& o) {
  // Under mpirun, as `experiment`: rank 0 tunes and hands each round's runs to the others.
  const MpiWorld world;
  if (servedRankZero(world)) return kOk;
  RankPool ranks(world);
  FilePlan plan;
  plan.input("--study", o.study);
  const TuneSpec spec = loadTuneSpec(o.study, o.variant);  // InputError: exit 2 (main)
  const TuneFiles files(o.out.empty()
                            ? std::filesystem::path("out/tune") / fmt::format("{}-{}.csv", spec.name, o.variant)
                            : std::filesystem::path(o.out));
  planFiles(plan, files);
  if (o.dryRun) {
    printPlan(spec);
    return kOk;
  }
  std::unique_ptr<CsvLog> log;
  try {
    log = std::make_unique<CsvLog>(files.csv, recordColumns());
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  if (log->truncatedPartialLine())
    fmt::print(stderr, "note: {}: dropped a half-written last row\n", files.csv.string());
  fmt::print("tune {} ({}): {} rows already in {}\n", spec.name, o.variant, log->existingRows().size(),
             files.csv.string());
  std::fflush(stdout);

  RunnerOptions options;
  options.jobs = o.jobs;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  std::optional<StudyProgressDisplay> display;
  options.progress = [&](const StudyProgress& p) {
    if (display) display->update(p);
  };
  TuneHooks hooks;
  hooks.phaseStarted = [&](const std::string& label, const Study& pending, std::size_t total) {
    fmt::print(stderr, "{}: {} runs, {} already in the CSV, {} to run\n", label, total, total - pending.runs.size(),
               pending.runs.size());
    display.emplace(tty, label + ": ");
  };
  hooks.phaseFinished = [&](const std::string& /*label*/, const StudySummary& /*summary*/) {
    if (display) display->finish();
    display.reset();
  };
  // The threads of this process, or under mpirun the other ranks (RankPool::run calls runStudy
  // in a world of one).
  const StudyExecutor executor = ranks.executor();
  TuneResult result;
  {
    const StopOnSignal signals;
    options.cancel = signals.flag();
    result = tune(spec, *log, options, executor, hooks);
  }
  if (result.cancelled) {
    fmt::print("interrupted after {} runs: run the same command again to resume\n", result.runsDone);
    return kFailure;
  }
  const std::string command = fmt::format("sbcorla tune --study {} --variant {}", o.study, o.variant);
  const std::string summary = tuneSummaryText(spec, result);
  writeFileAtomically(files.best, bestSettingsYaml(spec, result));
  writeFileAtomically(files.report, tuneReportJson(spec, result).dump(2) + "\n");
  writeFileAtomically(files.summary, summary);
  if (!spec.test.seeds.empty()) writeFileAtomically(files.study, comparisonStudyYaml(spec, result, command));
  fmt::print("\n{}\n{} runs this time; the CSV is {}\nbest settings: {}\nreport: {}\n", summary, result.runsDone,
             files.csv.string(), files.best.string(), files.report.string());
  if (!spec.test.seeds.empty()) fmt::print("comparison study: {}\n", files.study.string());
  if (result.invalid) {
    fmt::print(stderr,
               "error: {} runs have valid=false (a solution the validator rejects, or an error): see the note "
               "column of {}\n",
               result.invalid, files.csv.string());
    return kFailure;
  }
  return kOk;
}

}  // namespace

Command addTuneCommand(CLI::App& root) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* app = root.add_subcommand(
      "tune", "Tune EL's parameters (Table A.3) per application by successive halving on the study runner.");
  app->add_option("--study", o->study, "Tune file (YAML; docs/tuning.md), e.g. experiments/tune/el_tune.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--variant", o->variant, "Which variant of the tune file to run")
      ->check(CLI::IsMember({"quick", "full"}))
      ->capture_default_str();
  app->add_option("--out", o->out,
                  "CSV of every run, written or resumed (default: out/tune/TUNE-VARIANT.csv); the other outputs go "
                  "beside it: -best.yaml, -report.json, -summary.txt, -study.yaml");
  app->add_option("--jobs", o->jobs, "Runs at once (default: every core); each run is single-threaded")
      ->check(positiveFinite());
  app->add_flag("--dry-run", o->dryRun, "Print the schedule and the candidates, and exit (writes nothing)");
  app->footer(
      "Every application is tuned on its own: round 1 runs every candidate (Table A.3's defaults and settings "
      "drawn from the search space by tune_seed) on the first training seeds; each later round keeps the best "
      "1/eta by mean rank, team by team (fewer robots unserved first, then the lower cost), and runs them on "
      "eta times the seeds; the defaults run every round, so the last round compares the choice with them on "
      "every training team. Then the best and the defaults run on the unseen test teams. Every run is a row of "
      "one CSV: a rerun (after Ctrl-C, say) skips the runs already there and gives the same result. Under "
      "mpirun, rank 0 tunes and hands every round's runs out to the other ranks (as `experiment` does; "
      "--jobs is then ignored). Exit status 4 when interrupted or a run's solution fails validation.");
  return {app, [o] { return runTune(*o); }, /*usesRanks=*/true};
}

}  // namespace sbcorla::cli
