// sbcorla experiment: run a study (experiments/*.yaml) into a CSV, resumably, in parallel.

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "rank_service.hpp"
#include "sbcorla/cluster/distributed_study.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/experiment/study.hpp"
#include "sbcorla/io/input_error.hpp"
#include "study_progress.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

namespace {

struct ExperimentOptions {
  std::string study, variant = "quick", out;
  unsigned jobs = 0;
  bool dryRun = false;
};

/// The CSV, checked before any run (the default one too): it is read back to resume, so an
/// existing one must be a regular file (not a FIFO or a device), and it is appended to, so
/// it must be writable and not the study; its directory is created when missing, in a
/// writable parent.
void planLog(FilePlan& files, const std::filesystem::path& out) {
  struct stat st {};
  if (::stat(out.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode))
    throw InputError(
        out.string(), 0, 0,
        "--out must be a regular file (the CSV is read back to resume the study), got " + fileKind(st.st_mode));
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (files.directory("--out's directory", dir.string()).empty()) files.output("--out", out.string());
}

int runExperiment(const ExperimentOptions& o) {
  // Under mpirun: every rank but 0 runs what rank 0 hands out, and nothing else (rank 0
  // alone reads the CSV and writes it). Rank 0's pool is made first, so that whatever stops
  // it (a bad file, a signal) tells the others to stop too.
  const MpiWorld world;
  if (servedRankZero(world)) return kOk;
  RankPool ranks(world);
  FilePlan files;
  files.input("--study", o.study);
  const Study study = loadStudy(o.study, o.variant);  // InputError: exit 2 (main)
  for (const auto& w : study.warnings) fmt::print(stderr, "warning: {}\n", w);
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path("out/experiments") / fmt::format("{}-{}.csv", study.name, o.variant)
                    : std::filesystem::path(o.out);
  planLog(files, out);
  if (o.dryRun) {
    const auto pending =
        pendingRuns(study, std::filesystem::exists(out) ? readCsv(out).rows : std::vector<std::vector<std::string>>{});
    fmt::print("study {} ({}): {} runs, {} already in {}, {} to run\n", study.name, o.variant, study.runs.size(),
               study.runs.size() - pending.size(), out.string(), pending.size());
    for (const RunSpec& r : study.runs) {
      const bool todo = std::find(pending.begin(), pending.end(), &r) != pending.end();
      fmt::print("{} {}  (time limit {} s)\n", todo ? "pending" : "done   ", r.label(), formatSeconds(r.timeLimit));
    }
    return kOk;
  }
  std::unique_ptr<CsvLog> log;
  try {
    log = std::make_unique<CsvLog>(out, recordColumns());
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  if (log->truncatedPartialLine()) fmt::print(stderr, "note: {}: dropped a half-written last row\n", out.string());
  const auto pending = pendingRuns(study, log->existingRows());
  fmt::print("study {} ({}): {} runs, {} already in {}, {} to run{}\n", study.name, o.variant, study.runs.size(),
             study.runs.size() - pending.size(), out.string(), pending.size(),
             world.distributed() ? fmt::format(" on {} MPI ranks", world.size() - 1) : "");
  std::fflush(stdout);
  RunnerOptions options;
  options.jobs = o.jobs;
  StudyProgressDisplay display(::isatty(STDERR_FILENO) != 0);
  options.progress = [&](const StudyProgress& p) { display.update(p); };
  StudySummary s;
  {
    const StopOnSignal signals;
    options.cancel = signals.flag();
    s = ranks.run(study, *log, options);
  }
  display.finish();
  fmt::print("{} runs written to {} in {}{}\n", s.progress.done, out.string(), clockText(s.progress.elapsedSeconds),
             s.cancelled ? "; interrupted: run the same command again to resume" : "");
  if (s.progress.invalid) {
    fmt::print(stderr,
               "error: {} runs have valid=false (a solution the validator rejects, or an error): see the "
               "note column of {}\n",
               s.progress.invalid, out.string());
    return kFailure;
  }
  return s.cancelled ? kFailure : kOk;
}

}  // namespace

Command addExperimentCommand(CLI::App& root) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* app = root.add_subcommand("experiment",
                                      "Run a study (experiments/*.yaml): one CSV row per run, in parallel, resumable.");
  app->add_option("--study", o->study, "Study YAML file (docs/experiments.md)")->required()->check(CLI::ExistingFile);
  app->add_option("--variant", o->variant, "Which variant of the study to run")
      ->check(CLI::IsMember({"quick", "full"}))
      ->capture_default_str();
  app->add_option("--out", o->out, "CSV to write or resume (default: out/experiments/STUDY-VARIANT.csv)");
  app->add_option("--jobs", o->jobs, "Runs at once (default: every core); each run is single-threaded")
      ->check(positiveFinite());
  app->add_flag("--dry-run", o->dryRun, "List the runs (done or pending) and exit");
  app->footer(
      "A rerun skips the runs already in the CSV; Ctrl-C abandons the runs in flight (they are not "
      "written) so that the same command resumes. EL traces of runs with `trace: true` go to "
      "STUDY-VARIANT-traces/ beside the CSV. Exit status 4 when a run's solution fails validation.\n"
      "Under mpirun (mpirun -np N sbcorla experiment ...), rank 0 hands the runs out to the N-1 others, "
      "one run per rank at a time, and writes the CSV; --jobs is then ignored. The rows are those of a "
      "run in one process (times aside), so a study started under mpirun can be resumed without it and "
      "the other way round.");
  return {app, [o] { return runExperiment(*o); }, /*usesRanks=*/true};
}

}  // namespace sbcorla::cli
