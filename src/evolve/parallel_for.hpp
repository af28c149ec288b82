#pragma once
// Work spread over threads by index (private to src/evolve): each index's result goes to its
// own slot, so the outcome never depends on how many threads ran.

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace sbcorla::detail {

/// Runs f(index, worker) for index in [0, count) on `workers` threads (the calling one is
/// worker 0); stops handing out work once `stop()` is true. Returns false when it stopped
/// early. The first exception thrown by f is rethrown once every thread has ended.
template <class F, class Stop>
bool parallelFor(std::size_t count, std::size_t workers, F&& f, Stop&& stop) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> aborted{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  const auto work = [&](std::size_t worker) {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < count;) {
        if (aborted.load() || stop()) {
          aborted.store(true);
          return;
        }
        f(i, worker);
      }
    } catch (...) {
      const std::lock_guard lock(errorMutex);
      if (!error) error = std::current_exception();
      aborted.store(true);
    }
  };
  {
    std::vector<std::jthread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
  }
  if (error) std::rethrow_exception(error);
  return !aborted.load();
}

}  // namespace sbcorla::detail
