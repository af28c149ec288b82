#include "sbcorla/service/chunk_use.hpp"

#include <unistd.h>

#include <stdexcept>

#include "sbcorla/chunks/harvest.hpp"
#include "sbcorla/chunks/repository.hpp"
#include "sbcorla/io/input_error.hpp"

namespace sbcorla::service {

void checkRepository(const std::string& path) {
  try {
    const ChunkRepository repo(path, ChunkRepository::Access::ReadOnly);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, 0, std::string("--repo: cannot use the repository: ") + e.what());
  }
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

}  // namespace sbcorla::service
