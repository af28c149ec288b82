#include "open_repository.hpp"

namespace sbcorla::cli {

std::shared_ptr<LearnedStore> openRepository(const std::string& location, bool written) {
  return onRepository(location,
                      [&] { return openStore(location, written ? StoreAccess::ReadWrite : StoreAccess::ReadOnly); });
}

bool repositoryExists(const std::string& location) {
  return onRepository(location, [&] { return storeExists(location); });
}

void planRepository(FilePlan& files, std::string_view flag, const std::string& location, bool written) {
  if (const auto file = onRepository(location, [&] { return storeFile(location); }))
    files.repository(flag, file->string(), written);
}

}  // namespace sbcorla::cli
