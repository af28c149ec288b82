#include "sbcorla/service/learn_request.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/input_error.hpp"

namespace sbcorla::service {

namespace {

/// Runs `f` (a store operation), every failure (not a repository, newer, read-only, locked)
/// as bad input naming the store.
template <class F>
auto onStore(const std::string& location, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;
  } catch (const StoreLocked& e) {
    throw InputError(redactedLocation(location), 0, 0,
                     fmt::format("--repo: the repository is locked by another writer (gave up after waiting {:g} s; a "
                                 "longer lock timeout waits longer)",
                                 e.waitedSeconds()));
  } catch (const std::runtime_error& e) {
    throw InputError(redactedLocation(location), 0, 0, std::string("--repo: cannot use the repository: ") + e.what());
  }
}

/// The teacher's request: the store given when the teacher reads one, no chunk uses counted
/// (harvesting counts them), no reserve (nothing is written in a hurry).
SolveRequest teacherRequest(LearnRequest& r, const std::shared_ptr<LearnedStore>& store) {
  SolveRequest t = std::move(r.teacher);
  t.repository.clear();
  const SolverEntry* entry = findSolver(t.algorithm);
  t.store = entry && entry->store != StoreUse::None ? store : nullptr;
  t.countChunkUse = false;
  t.reserveForWriting = false;
  return t;
}

}  // namespace

LearnJob::LearnJob(LearnRequest request)
    : store_(onStore(request.repository,
                     [&] { return openStore(request.repository, StoreAccess::ReadWrite, request.storeOptions); })),
      teacher_(teacherRequest(request, store_)),
      location_(std::move(request.repository)) {}

LearnOutcome LearnJob::run() {
  LearnOutcome out;
  out.teacher = teacher_.run();  // validated
  const Problem& p = teacher_.request().problem;
  const TeamSolution& solution = out.teacher.result.solution;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<FirstLevelChunk> chunks = harvestChunks(p, solution);
  const std::vector<CoalitionTemplate> coalitions = harvestCoalitions(p, solution);
  out.harvestSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.chunksHarvested = chunks.size();
  out.coalitionsHarvested = coalitions.size();
  const LearnedResult stored = onStore(location_, [&] { return store_->storeLearned(chunks, {}, coalitions); });
  out.chunks = stored.chunks;
  out.coalitions = stored.coalitions;
  out.chunkTotal = onStore(location_, [&] { return store_->chunkCount(); });
  out.coalitionTotal = onStore(location_, [&] { return store_->coalitionCount(); });
  return out;
}

}  // namespace sbcorla::service
