#include "sbcorla/chunks/eca_v2.hpp"

#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/search/incumbent.hpp"

namespace sbcorla {

const ParamTable<EcaV2Params>& ecaV2ParamTable() {
  static const ParamTable<EcaV2Params> table = [] {
    ParamTable<EcaV2Params> t("eca2");
    t.embed(ecaParamTable(), SBCORLA_FIELD(eca));
    t.add("ca_trials", SBCORLA_FIELD(ca.trials), anyValue<std::uint64_t>(),
          "CA orderings for the robots the chunks leave (0: all)");
    t.add("chunk_share", SBCORLA_FIELD(chunkShare), between(0.0, 1.0, true),
          "of the time left, the most the chunk phase may take", "chunk share");
    t.rule([](const EcaV2Params& p) {
      p.ca.validate();
      if (p.ca.base) throw std::invalid_argument("ECA v.2 builds CA's base solution itself");
    });
    return t;
  }();
  return table;
}

void EcaV2Params::validate() const { ecaV2ParamTable().check(*this); }

EcaV2Solver::EcaV2Solver(EcaV2Params params, std::shared_ptr<const LearnedStore> store)
    : params_(std::move(params)), store_(std::move(store)) {
  params_.validate();
}

EcaV2Solver::EcaV2Solver(EcaV2Params params, std::vector<FirstLevelChunk> chunks)
    : params_(std::move(params)), chunks_(std::move(chunks)) {
  params_.validate();
}

std::string EcaV2Solver::summary(const SolveResult& r) const {
  const auto& x = r.stats.extra;
  return fmt::format("first solution {}, {:.4f} s in all; best from {}: {} robots served by chunks, {} from schemas",
                     firstSolutionText(r.stats), r.stats.elapsedSeconds, x.value("best_from", std::string("none")),
                     x.value("chunk_assigned", 0), x.value("schema_assigned", 0));
}

SolveResult EcaV2Solver::solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) {
  // Phase 1: the chunks, within their share of the time.
  SolveResult chunked;
  chunked.figures = computeFigures(problem, chunked.solution);
  const bool haveChunks = chunks_ || store_;
  if (haveChunks) {
    const Termination chunkStop = termination.child(params_.chunkShare);
    const auto eca = chunks_ ? std::make_unique<ChunkSearchSolver>(params_.eca, false, *chunks_)
                             : std::make_unique<ChunkSearchSolver>(params_.eca, false, store_);
    eca->setHooks({hooks_.warning, {}});
    chunked = eca->solve(problem, chunkStop, progress);
  }
  // The phases report their own progress; the incumbent keeps the best of them.
  Incumbent best(problem, termination);
  std::string from;
  const std::size_t chunkAssigned = chunked.figures.assigned.size();
  const auto consider = [&](const SolveResult& r, const char* source) {
    if (best.offer(r.solution, r.figures, r.stats.bestSolutionSeconds)) from = source;
  };
  consider(chunked, "chunks");
  // Phase 2: schemas for the robots the chunks left, on top of what they built.
  std::uint64_t iterations = chunked.stats.iterations;
  if (!chunked.figures.complete && !termination.shouldStop(0)) {
    if (chunkAssigned > 0) {
      CaParams ca = params_.ca;
      ca.base = chunked.solution;
      SolveResult filled = CaSolver(ca).solve(problem, termination, progress);
      iterations += filled.stats.iterations;
      consider(filled, "chunks+schemas");
    }
    if (!best.figures().complete && !termination.shouldStop(0)) {
      SolveResult plain = CaSolver(params_.ca).solve(problem, termination, progress);
      iterations += plain.stats.iterations;
      consider(plain, "schemas");
    }
  }
  best.setIterations(iterations);
  SolveResult result = best.result(SolveStatus::Timeout, termination.check(0).value_or(StopReason::Completed));
  const std::size_t assigned = result.figures.assigned.size();
  const bool chunksKept = from == "chunks" || from == "chunks+schemas";
  result.stats.extra = {{"best_from", from},
                        {"chunk_assigned", chunksKept ? chunkAssigned : 0},
                        {"schema_assigned", chunksKept ? assigned - chunkAssigned : assigned},
                        {"repository_found", haveChunks},
                        {"eca", chunked.stats.extra}};
  if (chunked.stats.extra.contains("uncovered"))
    result.stats.extra["uncovered_by_chunks"] = chunked.stats.extra["uncovered"];
  result.stats.bestFrom = from;
  return result;
}

}  // namespace sbcorla
