#pragma once
// Fresh store locations for the tests that run against every registered store backend
// (test_store_contract.cpp).

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "support/paths.hpp"

namespace sbcorla::test {

/// A location of its own for one test, on one backend, gone with the object (for SQLite a
/// file in a temporary directory). `available()` is false, with the reason in `why()`, for a
/// backend that has no scratch location here (e.g. no server to reach).
class ScratchStore {
 public:
  explicit ScratchStore(const std::string& scheme);
  ~ScratchStore();
  ScratchStore(const ScratchStore&) = delete;
  ScratchStore& operator=(const ScratchStore&) = delete;

  [[nodiscard]] bool available() const { return !location_.empty(); }
  [[nodiscard]] const std::string& why() const { return why_; }
  /// The location (valid when available).
  [[nodiscard]] const std::string& location() const { return location_; }

 private:
  std::unique_ptr<TempDir> dir_;
  std::string location_, why_;
  std::function<void()> cleanUp_;
};

/// How a backend other than SQLite gives scratch locations to the tests: `make(n)` returns a
/// fresh location (unique for n) and a function that removes it, or nullopt when it cannot
/// (then the tests are skipped with `why`). A backend's test support calls it once.
struct ScratchMaker {
  std::function<std::optional<std::pair<std::string, std::function<void()>>>(std::size_t n)> make;
  std::string why;  ///< why there is no location when make gives none
};
void registerScratchMaker(const std::string& scheme, ScratchMaker maker);

}  // namespace sbcorla::test
