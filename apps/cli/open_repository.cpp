#include "open_repository.hpp"

#include "validators.hpp"

namespace sbcorla::cli {

namespace {
double lockTimeoutSeconds = kDefaultLockTimeoutSeconds;
}  // namespace

void addLockTimeoutOption(CLI::App* command) {
  lockTimeoutSeconds = kDefaultLockTimeoutSeconds;  // a new parse starts from the default (the fuzz target parses many)
  command
      ->add_option("--lock-timeout", lockTimeoutSeconds,
                   "Seconds to wait for a repository another process is writing before giving up (exit 2); reads "
                   "never wait for a writer")
      ->check(nonNegativeFinite())
      ->capture_default_str();
}

StoreOptions repositoryOptions() {
  StoreOptions options;
  options.lockTimeoutSeconds = lockTimeoutSeconds;
  return options;
}

std::shared_ptr<LearnedStore> openRepository(const std::string& location, bool written) {
  return onRepository(location, [&] {
    return openStore(location, written ? StoreAccess::ReadWrite : StoreAccess::ReadOnly, repositoryOptions());
  });
}

bool repositoryExists(const std::string& location) {
  return onRepository(location, [&] { return storeExists(location); });
}

void planRepository(FilePlan& files, std::string_view flag, const std::string& location, bool written) {
  if (const auto file = onRepository(location, [&] { return storeFile(location); }))
    files.repository(flag, file->string(), written);
}

}  // namespace sbcorla::cli
