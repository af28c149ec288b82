#include "support/store_locations.hpp"

#include <atomic>
#include <map>
#include <mutex>

#ifdef SBCORLA_WITH_POSTGRESQL
#include "support/pg_scratch.hpp"
#endif

namespace sbcorla::test {

namespace {
std::mutex& makersMutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, ScratchMaker>& makers() {
  static std::map<std::string, ScratchMaker> all;
  return all;
}
}  // namespace

void registerScratchMaker(const std::string& scheme, ScratchMaker maker) {
  const std::lock_guard lock(makersMutex());
  makers()[scheme] = std::move(maker);
}

ScratchStore::ScratchStore(const std::string& scheme) {
#ifdef SBCORLA_WITH_POSTGRESQL
  // Registered on first use (not by a static initialiser, which the linker drops from a
  // static library nothing else names): only a test that asks for it finds the server.
  static std::once_flag pg;
  if (scheme == "postgresql") std::call_once(pg, registerPgScratchMaker);
#endif
  static std::atomic<std::size_t> counter{0};
  const std::size_t n = counter.fetch_add(1);
  if (scheme == "sqlite") {
    dir_ = std::make_unique<TempDir>();
    location_ = "sqlite:" + (dir_->path() / ("store" + std::to_string(n) + ".db")).string();
    return;
  }
  ScratchMaker maker;
  {
    const std::lock_guard lock(makersMutex());
    const auto it = makers().find(scheme);
    if (it == makers().end()) {
      why_ = "no scratch location for store backend '" + scheme + "' in the tests (tests/support/store_locations.hpp)";
      return;
    }
    maker = it->second;
  }
  if (auto made = maker.make(n)) {
    location_ = made->first;
    cleanUp_ = made->second;
  } else {
    why_ = maker.why.empty() ? "store backend '" + scheme + "' has no scratch location here" : maker.why;
  }
}

ScratchStore::~ScratchStore() {
  if (cleanUp_) cleanUp_();
}

}  // namespace sbcorla::test
