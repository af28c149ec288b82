#include "sbcorla/chunks/chunk_use.hpp"

#include <exception>
#include <vector>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/store_factory.hpp"

namespace sbcorla {

nlohmann::json recordChunkUse(const std::string& location, const Problem& problem, const TeamSolution& solution,
                              const StoreOptions& options) {
  try {
    std::vector<std::string> keys;
    for (const FirstLevelChunk& c : harvestChunks(problem, solution)) keys.push_back(c.key());
    if (keys.empty()) return {{"recorded", 0}, {"plan_chunks", 0}};
    // Asked first, read-only: a store the user cannot write is left as it is, never touched.
    if (!openStore(location, StoreAccess::ReadOnly, options)->writable())
      return {{"recorded", false},
              {"why", redactedLocation(location) + ": the repository is read-only; uses not counted"}};
    const auto store = openStore(location, StoreAccess::ReadWrite, options);
    return {{"recorded", store->recordUse(keys)}, {"plan_chunks", keys.size()}};
  } catch (const std::exception& e) {
    return {{"recorded", false}, {"why", std::string("uses not counted: ") + e.what()}};
  }
}

}  // namespace sbcorla
