#pragma once
// Opening the SCS repository a command names, with every failure reported as bad input
// that names the file.

#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/repository.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::cli {

/// Runs `f` (a repository operation), reporting its failure as InputError naming the file.
template <typename F>
auto onRepository(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, 0, std::string("--repo: cannot use the repository: ") + e.what());
  }
}

/// Opens `path` read-only, or for writing when `written`. Throws InputError naming the file
/// for one that is not a repository, of a newer schema, read-only when written, or locked.
[[nodiscard]] std::unique_ptr<ChunkRepository> openRepository(const std::string& path, bool written);

}  // namespace sbcorla::cli
