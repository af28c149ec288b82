#pragma once
// Opening the learned store a command names with --repo (a location: a file path or
// SCHEME:..., store_factory.hpp), with every failure reported as bad input that names it;
// how long it waits for another writer's lock (--lock-timeout).

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "file_plan.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/input_error.hpp"

namespace sbcorla::cli {

/// --lock-timeout SECONDS on a command that opens a repository (every one sets the same value;
/// a new parse starts from the default, kDefaultLockTimeoutSeconds).
void addLockTimeoutOption(CLI::App* command);
/// How the command's repositories are opened (the lock timeout given).
[[nodiscard]] StoreOptions repositoryOptions();

/// Runs `f` (a store operation), reporting its failure as InputError naming the location.
template <typename F>
auto onRepository(const std::string& location, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;
  } catch (const StoreLocked& e) {  // nothing was done: another writer holds the repository
    throw InputError(redactedLocation(location), 0, 0,
                     fmt::format("--repo: the repository is locked by another writer (gave up after waiting {:g} s; "
                                 "--lock-timeout SECONDS waits longer)",
                                 e.waitedSeconds()));
  } catch (const std::invalid_argument& e) {  // a location that names no store
    const std::string named = redactedLocation(location);
    std::string why = e.what();
    if (why.starts_with(named + ": ")) why.erase(0, named.size() + 2);  // named once, first
    throw InputError(named, 0, 0, "--repo: " + why);
  } catch (const std::runtime_error& e) {
    throw InputError(redactedLocation(location), 0, 0, std::string("--repo: cannot use the repository: ") + e.what());
  }
}

/// Opens `location` read-only, or for writing when `written`. Throws InputError naming it
/// for one that is not a repository, of a newer schema, read-only when written, or locked.
[[nodiscard]] std::shared_ptr<LearnedStore> openRepository(const std::string& location, bool written);

/// Whether a store exists at `location`; InputError for a location that names no store.
[[nodiscard]] bool repositoryExists(const std::string& location);

/// The checks of FilePlan::repository on the file of a store kept in one (nothing for a
/// store that is not a file: its backend checks it when it opens).
void planRepository(FilePlan& files, std::string_view flag, const std::string& location, bool written);

}  // namespace sbcorla::cli
