#pragma once
// Opening the learned store a command names with --repo (a location: a file path or
// SCHEME:..., store_factory.hpp), with every failure reported as bad input that names it.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "file_plan.hpp"
#include "sbcorla/chunks/learned_store.hpp"
#include "sbcorla/chunks/store_factory.hpp"
#include "sbcorla/io/input_error.hpp"

namespace sbcorla::cli {

/// Runs `f` (a store operation), reporting its failure as InputError naming the location.
template <typename F>
auto onRepository(const std::string& location, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;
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
