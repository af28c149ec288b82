#include "sbcorla/chunks/eca_v2.hpp"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

void EcaV2Params::validate() const {
  eca.validate();
  ca.validate();
  if (!(chunkShare > 0 && chunkShare <= 1))
    throw std::invalid_argument(fmt::format("chunk share must be in (0, 1], got {}", chunkShare));
  if (ca.base) throw std::invalid_argument("ECA v.2 builds CA's base solution itself");
}

EcaV2Solver::EcaV2Solver(EcaV2Params params) : params_(std::move(params)) { params_.validate(); }

EcaV2Solver::EcaV2Solver(EcaV2Params params, std::vector<FirstLevelChunk> chunks)
    : params_(std::move(params)), chunks_(std::move(chunks)) {
  params_.validate();
}

SolveResult EcaV2Solver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  // Phase 1: the chunks, within their share of the time.
  SolveResult chunked;
  chunked.figures = computeFigures(problem, chunked.solution);
  const bool haveChunks = chunks_ || std::filesystem::exists(params_.eca.repository);
  if (haveChunks) {
    Termination chunkStop = termination;
    if (const auto left = termination.remainingSeconds())
      chunkStop.timeLimit(termination.elapsed() + params_.chunkShare * *left);
    const auto eca = chunks_ ? std::make_unique<ChunkSearchSolver>(params_.eca, false, *chunks_)
                             : std::make_unique<ChunkSearchSolver>(params_.eca, false);
    chunked = eca->solve(problem, chunkStop, progress);
  }
  SolveResult best = chunked;
  std::string from = chunked.figures.assigned.empty() ? "" : "chunks";
  const std::size_t chunkAssigned = chunked.figures.assigned.size();
  const auto consider = [&](SolveResult r, const char* source) {
    if (r.figures.assigned.empty() || !isBetter(r.figures, best.figures)) return;
    best.solution = std::move(r.solution);
    best.figures = r.figures;
    best.stats.bestSolutionSeconds = r.stats.bestSolutionSeconds;
    if (best.stats.firstSolutionSeconds < 0) best.stats.firstSolutionSeconds = r.stats.firstSolutionSeconds;
    from = source;
  };
  // Phase 2: schemas for the robots the chunks left, on top of what they built.
  std::uint64_t iterations = chunked.stats.iterations;
  if (!chunked.figures.complete && !termination.shouldStop(0)) {
    if (chunkAssigned > 0) {
      CaParams ca = params_.ca;
      ca.base = chunked.solution;
      SolveResult filled = CaSolver(ca).solve(problem, termination, progress);
      iterations += filled.stats.iterations;
      consider(std::move(filled), "chunks+schemas");
    }
    if (!best.figures.complete && !termination.shouldStop(0)) {
      SolveResult plain = CaSolver(params_.ca).solve(problem, termination, progress);
      iterations += plain.stats.iterations;
      consider(std::move(plain), "schemas");
    }
  }
  best.status = best.figures.assigned.empty() ? SolveStatus::Timeout : SolveStatus::Feasible;
  best.stats.elapsedSeconds = termination.elapsed();
  best.stats.iterations = iterations;
  best.stats.stoppedBy = termination.check(0).value_or(StopReason::Completed);
  const std::size_t assigned = best.figures.assigned.size();
  const bool chunksKept = from == "chunks" || from == "chunks+schemas";
  best.stats.extra = {{"best_from", from},
                      {"chunk_assigned", chunksKept ? chunkAssigned : 0},
                      {"schema_assigned", chunksKept ? assigned - chunkAssigned : assigned},
                      {"repository_found", haveChunks},
                      {"eca", chunked.stats.extra}};
  if (chunked.stats.extra.contains("uncovered")) best.stats.extra["uncovered_by_chunks"] = chunked.stats.extra["uncovered"];
  return best;
}

}  // namespace sbcorla
