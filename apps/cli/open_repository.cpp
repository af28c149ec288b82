#include "open_repository.hpp"

#include <unistd.h>

#include "sbcorla/chunks/harvest.hpp"

namespace sbcorla::cli {

std::unique_ptr<ChunkRepository> openRepository(const std::string& path, bool written) {
  return onRepository(path, [&] {
    return std::make_unique<ChunkRepository>(
        path, written ? ChunkRepository::Access::ReadWrite : ChunkRepository::Access::ReadOnly);
  });
}

nlohmann::json recordChunkUse(const std::string& path, const Problem& problem, const TeamSolution& solution) {
  try {
    std::vector<std::string> keys;
    for (const FirstLevelChunk& c : harvestChunks(problem, solution)) keys.push_back(c.key());
    if (keys.empty()) return {{"recorded", 0}, {"plan_chunks", 0}};
    if (::access(path.c_str(), W_OK) != 0)
      return {{"recorded", false}, {"why", path + ": the repository is read-only; uses not counted"}};
    ChunkRepository repo(path, ChunkRepository::Access::ReadWrite);
    return {{"recorded", repo.recordUse(keys)}, {"plan_chunks", keys.size()}};
  } catch (const std::exception& e) {
    return {{"recorded", false}, {"why", std::string("uses not counted: ") + e.what()}};
  }
}

}  // namespace sbcorla::cli
