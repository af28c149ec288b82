// One run of a study: generate, solve or learn (+ ECA), validate, measure.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk_library.hpp"
#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/learning.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/evolve/el_trace.hpp"
#include "sbcorla/experiment/runner.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/model/validator.hpp"
#include "sbcorla/portfolio/registry.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The generated problem, read back from its YAML text as `sbcorla solve` would read it.
Problem readGenerated(Application app, int robots, std::uint64_t seed, double* parseSeconds) {
  const Problem generated = generateApplication(app, robots, seed);
  const std::string team = teamToYaml(generated.team), task = taskToYaml(generated.team, generated.task);
  const auto t0 = Clock::now();
  ParsedTeamFile file = parseTeamText(team, "team.yaml");
  Task parsed = parseTaskText(task, "task.yaml", file.team);
  if (parseSeconds) *parseSeconds = since(t0);
  return Problem{std::move(file.team), std::move(parsed)};
}

bool accepts(std::string_view algo, std::string_view key) {
  const SolverEntry* e = findSolver(algo);
  return e && e->accepts(key);
}

/// A run's termination: its time limit, its stop flag, and the study's cancellation.
Termination runTermination(const RunContext& ctx, double seconds) {
  Termination t = ctx.study ? ctx.study->child() : Termination{};
  t.timeLimit(seconds).cancelOn(ctx.stop);
  return t;
}

void appendNote(std::string& note, const std::string& text) { note += (note.empty() ? "" : "; ") + text; }

/// Validates and records the figures the validator computes; returns whether valid.
bool checkSolution(const Problem& p, const SolveResult& r, const std::string& who, SolutionFigures& figures,
                   std::string& note) {
  const ValidationReport report = validate(p, r.solution);
  figures = report.figures;
  if (!report.valid()) {
    appendNote(note, fmt::format("{} solution invalid ({} violations; first [{}] {})", who, report.violations.size(),
                                 ruleName(report.violations.front().rule), report.violations.front().message));
    return false;
  }
  if (report.figures.assigned != r.figures.assigned || std::abs(report.figures.cost - r.figures.cost) > 1e-6) {
    appendNote(note, fmt::format("{} reported {} assigned, cost {:.10g}; the validator counts {}, {:.10g}", who,
                                 r.figures.assigned.size(), r.figures.cost, report.figures.assigned.size(),
                                 report.figures.cost));
    return false;
  }
  return true;
}

std::string stoppedBy(const RunSpec& spec, const SolveResult& r, const std::atomic<bool>& stop) {
  if (spec.stopAtFirst && stop.load() && r.stats.firstSolutionSeconds >= 0) return "first solution";
  return r.stats.toJson().value("stopped_by", std::string("?"));
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

/// Stops the solver at its first solution when the run asks for it.
ProgressFn firstSolutionStop(const RunSpec& spec, std::atomic<bool>* stop) {
  if (!spec.stopAtFirst) return {};
  return [stop](const ProgressEvent& e) {
    if (e.best && !e.best->assigned.empty()) stop->store(true);
  };
}

/// EL on `p`, harvesting, second-level chunks; the chunks harvested are returned.
std::vector<FirstLevelChunk> learn(const RunSpec& spec, const RunContext& ctx, const Problem& p, RunRecord& rec,
                                   SolveResult& result) {
  const std::string_view teacherName = spec.kind == RunKind::Learn ? std::string_view(spec.algorithm) : kStudyTeacher;
  nlohmann::json params = spec.params;
  if (accepts(teacherName, "seed") && !params.contains("seed")) params["seed"] = spec.seed;
  if (accepts(teacherName, "threads")) params["threads"] = 1;
  const std::unique_ptr<Solver> teacher = makeSolver(teacherName, params);
  std::vector<GenerationReport> trace;
  teacher->setHooks({.generation = [&trace](const GenerationReport& g, const TeamSolution&) { trace.push_back(g); }});
  Termination termination = runTermination(ctx, spec.timeLimit);
  LearnedPlan plan = learnFrom(*teacher, p, termination);
  result = plan.result;
  LearnFigures l;
  l.totalSeconds = result.stats.elapsedSeconds;
  const EvolutionFigures evolution = result.stats.evolution.value_or(EvolutionFigures{0, "?", 0.0});
  l.generations = evolution.generations;
  l.stop = evolution.stop;
  if (!trace.empty()) {
    l.preprocessSeconds = trace.front().elapsedSeconds;
    if (l.generations > 0)
      l.perGenerationSeconds = (trace.back().elapsedSeconds - trace.front().elapsedSeconds) / l.generations;
    double best = trace.front().bestFitness;
    int streak = 0;
    for (std::size_t g = 1; g < trace.size(); ++g) {
      if (trace[g].bestFitness > best + 1e-12)
        best = trace[g].bestFitness, streak = 0;
      else
        l.maxNoImprovement = std::max(l.maxNoImprovement, ++streak);
    }
  }
  SolutionFigures figures;
  rec.valid = checkSolution(p, result, std::string(teacherName), figures, rec.note);
  l.assigned = figures.assigned.size();
  l.cost = figures.cost;
  l.edges = result.solution.edges.size();
  l.complete = figures.complete;
  std::vector<FirstLevelChunk> chunks;
  if (rec.valid) {
    chunks = std::move(plan.chunks);
    l.harvestSeconds = plan.harvestSeconds;
    const auto t0 = Clock::now();
    const ChunkLibrary library(p, chunks);
    l.secondLevelSeconds = since(t0);
    l.chunks = chunks.size();
  }
  if (spec.trace) {
    std::filesystem::create_directories(ctx.traceDir);
    const std::string name = fmt::format("{}{}-s{}{}-{:016x}.csv", applicationInfo(spec.app).letter, spec.robots,
                                         spec.seed, spec.series.empty() ? "" : "-" + spec.series, fnv1a(spec.key()));
    writeFileAtomically(ctx.traceDir / name, elTraceCsv(trace));
    rec.traceFile = (ctx.traceDir.filename() / name).generic_string();
  }
  rec.learn = l;
  return chunks;
}

/// The figures of the run's main (online) solver.
void record(const RunSpec& spec, const SolveResult& r, const SolutionFigures& f, const std::atomic<bool>& stop,
            RunRecord& rec) {
  rec.status = std::string(statusName(r.status));
  rec.stoppedBy = stoppedBy(spec, r, stop);
  if (r.stats.firstSolutionSeconds >= 0) rec.firstSolutionSeconds = r.stats.firstSolutionSeconds;
  rec.totalSeconds = r.stats.elapsedSeconds;
  rec.cost = f.cost;
  rec.successProbability = f.successProbability;
  rec.assigned = f.assigned.size();
  rec.complete = f.complete;
  rec.iterations = r.stats.iterations;
  if (r.stats.preprocessSeconds) rec.preprocessSeconds = *r.stats.preprocessSeconds;
}

void runSolve(const RunSpec& spec, const RunContext& ctx, RunRecord& rec) {
  const Problem p = readGenerated(spec.app, spec.robots, spec.seed, &rec.parseSeconds);
  nlohmann::json params = spec.params;
  if (accepts(spec.algorithm, "seed") && !params.contains("seed")) params["seed"] = spec.seed;
  std::unique_ptr<Solver> solver = makeSolver(spec.algorithm, params);
  Termination termination = runTermination(ctx, spec.timeLimit);
  const SolveResult r = solver->solve(p, termination, firstSolutionStop(spec, ctx.stop));
  SolutionFigures f;
  rec.valid = checkSolution(p, r, spec.algorithm, f, rec.note);
  record(spec, r, f, *ctx.stop, rec);
}

void runLearn(const RunSpec& spec, const RunContext& ctx, RunRecord& rec) {
  const Problem p = readGenerated(spec.app, spec.robots, spec.seed, &rec.parseSeconds);
  SolveResult r;
  learn(spec, ctx, p, rec, r);
  const LearnFigures& l = *rec.learn;
  SolutionFigures f;
  f.cost = l.cost;
  f.complete = l.complete;
  f.successProbability = validate(p, r.solution).figures.successProbability;
  f.assigned.resize(l.assigned);
  record(spec, r, f, *ctx.stop, rec);
  rec.preprocessSeconds = l.preprocessSeconds;
}

/// A repository file only this run uses, removed (with SQLite's side files) when done.
class ScratchRepository {
 public:
  explicit ScratchRepository(const std::filesystem::path& dir) {
    static std::atomic<std::uint64_t> counter{0};
    std::filesystem::create_directories(dir);
    file_ = dir / fmt::format("sbcorla-experiment-{}-{}.db", ::getpid(), counter.fetch_add(1));
    remove();
  }
  ~ScratchRepository() { remove(); }
  ScratchRepository(const ScratchRepository&) = delete;
  ScratchRepository& operator=(const ScratchRepository&) = delete;
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  void remove() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(file_.string() + suffix, ec);
  }
  std::filesystem::path file_;
};

void runLearnThenEca(const RunSpec& spec, const RunContext& ctx, RunRecord& rec) {
  const Problem train = readGenerated(spec.app, spec.robots, spec.seed, &rec.parseSeconds);
  SolveResult learned;
  const std::vector<FirstLevelChunk> chunks = learn(spec, ctx, train, rec, learned);
  rec.testSeed = spec.testSeed();
  const bool elValid = rec.valid;
  const ScratchRepository repo(ctx.scratchDir);
  // Through the factory, as any store: `sqlite:` names the backend whatever the file's name.
  const std::shared_ptr<LearnedStore> store = openStore("sqlite:" + repo.file().string(), StoreAccess::ReadWrite);
  store->storeChunks(chunks);
  const Problem test =
      spec.ecaTeam == EcaTeam::Same ? train : readGenerated(spec.app, spec.robots, spec.testSeed(), nullptr);
  nlohmann::json params = nlohmann::json::object();
  if (accepts(spec.algorithm, "seed")) params["seed"] = spec.seed;
  std::unique_ptr<Solver> solver = makeSolver(spec.algorithm, params, {store});
  Termination termination = runTermination(ctx, spec.onlineTimeLimit.value_or(spec.timeLimit));
  const SolveResult r = solver->solve(test, termination, firstSolutionStop(spec, ctx.stop));
  SolutionFigures f;
  rec.valid = checkSolution(test, r, spec.algorithm, f, rec.note) && elValid;
  record(spec, r, f, *ctx.stop, rec);
  if (!r.stats.uncovered.empty())
    appendNote(rec.note, fmt::format("{} robot types without chunks", r.stats.uncovered.size()));
}

}  // namespace

RunRecord executeRun(const RunSpec& spec, const RunContext& context) {
  if (!context.stop) throw std::invalid_argument("executeRun: the context needs a stop flag");
  RunRecord rec;
  rec.spec = spec;
  try {
    switch (spec.kind) {
      case RunKind::Solve: runSolve(spec, context, rec); break;
      case RunKind::Learn: runLearn(spec, context, rec); break;
      case RunKind::LearnThenEca: runLearnThenEca(spec, context, rec); break;
    }
  } catch (const std::invalid_argument& e) {
    rec.status = "error";
    rec.valid = false;
    appendNote(rec.note, std::string("error: ") + e.what());
  } catch (const std::runtime_error& e) {
    rec.status = "error";
    rec.valid = false;
    appendNote(rec.note, std::string("error: ") + e.what());
  }
  return rec;
}

}  // namespace sbcorla
