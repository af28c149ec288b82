// What every LearnedStore does the same way, on top of the backend's calls.

#include "sbcorla/chunks/learned_store.hpp"

#include <algorithm>
#include <chrono>
#include <set>

#include <fmt/format.h>

namespace sbcorla {

StoreLocked::StoreLocked(const std::string& location, double waitedSeconds)
    : std::runtime_error(fmt::format("{}: the repository is locked by another writer (gave up after waiting {:g} s)",
                                     location, waitedSeconds)),
      location_(location),
      waited_(waitedSeconds) {}

std::string skippedRowText(const SkippedRow& row) {
  return fmt::format("{} row {} cannot be read ({})", row.table == "coalitions" ? "coalition" : "chunk", row.id,
                     row.why);
}

std::string skippedRowsSuffix(const SkippedRows& rows) {
  std::string out;
  for (const SkippedRow& row : rows) out += (out.empty() ? ": " : "; ") + skippedRowText(row);
  return out;
}

std::string usageDefect(const ChunkUsage& u) {
  if (u.harvested < 0 || u.used < 0 || u.lastUsed < 0 || u.trials < 0 || u.successes < 0)
    return fmt::format(
        "usage figures cannot be negative, got harvested {}, used {}, last_used {}, trials {}, "
        "successes {}",
        u.harvested, u.used, u.lastUsed, u.trials, u.successes);
  if (u.successes > u.trials) return fmt::format("need 0 <= successes <= trials, got {} of {}", u.successes, u.trials);
  return {};
}

std::vector<FirstLevelChunk> LearnedStore::query(const std::optional<std::string>& outputType,
                                                 const std::optional<std::string>& robotType) const {
  std::vector<FirstLevelChunk> out;
  for (StoredChunk& s : queryStored(outputType, robotType)) out.push_back(std::move(s.chunk));
  return out;
}

std::vector<FirstLevelChunk> LearnedStore::relevantTo(const Problem& problem, SkippedRows* skipped) const {
  const Team& team = problem.team;
  std::vector<std::string> outputs;
  for (const TypeId t : problem.task.required) outputs.push_back(team.infoType(t).name);
  std::set<std::vector<std::string>> sets;  // robots of one type share one set: few distinct
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    std::vector<std::string> names;
    for (const SchemaId s : team.schemasOf(r)) names.push_back(team.schema(s).name);
    std::sort(names.begin(), names.end());
    sets.insert(std::move(names));
  }
  return relevantTo(outputs, {sets.begin(), sets.end()}, skipped);
}

std::size_t LearnedStore::recordUse(const std::vector<std::string>& keys) {
  const auto now =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch());
  return recordUse(keys, now.count());
}

LearnedResult LearnedStore::storeLearned(const std::vector<FirstLevelChunk>& chunks,
                                         const std::vector<ChunkOutcomes>& outcomes,
                                         const std::vector<CoalitionTemplate>& templates) {
  LearnedResult r;
  r.chunks = storeChunks(chunks);
  if (!outcomes.empty()) recordOutcomes(outcomes);
  if (!templates.empty()) r.coalitions = storeCoalitions(templates);
  return r;
}

CoalitionFound LearnedStore::serving(const CoalitionFilter& filter) const {
  std::vector<std::pair<double, std::int64_t>> kept;
  CoalitionFound found = visitServing(filter, [&](const CoalitionCandidate& c) { kept.emplace_back(c.cost, c.id); });
  std::sort(kept.begin(), kept.end());
  found.templates.reserve(kept.size());
  for (const auto& [cost, id] : kept)
    if (auto t = coalitionById(id, &found.skipped)) found.templates.push_back(std::move(*t));
  return found;
}

}  // namespace sbcorla
