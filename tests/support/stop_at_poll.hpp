#pragma once
// Deterministic cancellation for tests: a termination predicate that counts the polls a
// search makes and says stop at the k-th, so that a test can stop a search inside any
// phase (a point in its work, not in wall-clock time) and check what it returns.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

namespace sbcorla::test {

class PollCounter {
 public:
  /// @brief Stops at poll `stopAt` (0: never; only counts).
  explicit PollCounter(std::uint64_t stopAt = 0) : state_(std::make_shared<State>()) { state_->stopAt = stopAt; }
  /// @brief The predicate for Termination::stopWhen; copies share the count.
  [[nodiscard]] std::function<bool()> predicate() const {
    return [s = state_] {
      const auto n = s->polls.fetch_add(1, std::memory_order_relaxed) + 1;
      return s->stopAt != 0 && n >= s->stopAt;
    };
  }
  [[nodiscard]] std::uint64_t polls() const { return state_->polls.load(); }

 private:
  struct State {
    std::atomic<std::uint64_t> polls{0};
    std::uint64_t stopAt = 0;
  };
  std::shared_ptr<State> state_;
};

}  // namespace sbcorla::test
