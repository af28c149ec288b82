#include "open_repository.hpp"

namespace sbcorla::cli {

std::unique_ptr<ChunkRepository> openRepository(const std::string& path, bool written) {
  return onRepository(path, [&] {
    return std::make_unique<ChunkRepository>(
        path, written ? ChunkRepository::Access::ReadWrite : ChunkRepository::Access::ReadOnly);
  });
}

}  // namespace sbcorla::cli
