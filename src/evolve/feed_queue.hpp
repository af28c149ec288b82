#pragma once
// The feeds of one input in the order EL's pruning tries them, derived only as far as the
// order needs (private to src/evolve).

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "pruning_state.hpp"

namespace sbcorla::detail {

/// A feed of an input: the connection and the state it would instantiate.
struct Feed {
  std::uint32_t connection;
  State state;
};

/// Feeds in the order: existing instances first (they cost nothing more), in the order
/// offered; then by derivation cost, ties in the order offered. A feed's cost is derived
/// only once every feed that could come before it is known: the pending ones are visited
/// by ascending lower bound, and the cheapest derived one is handed out as soon as no
/// pending bound can beat it. So the first feeds that build cost one derivation or a few,
/// not one per candidate (a goal of A-100 offered ~80 partners for its own position).
class FeedQueue {
 public:
  /// Empties the queue, keeping its memory.
  void clear() {
    existing_.clear();
    pending_.clear();
    ready_.clear();
    nextExisting_ = offered_ = 0;
    heaped_ = false;
  }
  void addExisting(const Feed& f) {
    existing_.push_back(f);
    ++offered_;
  }
  /// A feed not yet built, whose cost is at least `bound` (infinite: it is never fed).
  void addPending(const Feed& f, double bound) {
    const auto order = static_cast<std::uint32_t>(offered_++);
    if (bound < kInf) pending_.push_back({f, bound, order});
  }

  /// The next feed, or none; `cost(state)` derives a pending one (kInf: it cannot be fed).
  template <class Cost>
  std::optional<Feed> next(Cost&& cost) {
    if (nextExisting_ < existing_.size()) return existing_[nextExisting_++];
    // Both are heaps by (value, order), the first first: orders are distinct, so pending
    // feeds come out as a stable sort by bound would give them, and mostly only a few do.
    const auto later = [](const Entry& a, const Entry& b) { return after(a, b); };
    if (!heaped_) {
      std::make_heap(pending_.begin(), pending_.end(), later);
      heaped_ = true;
    }
    while (!pending_.empty() && (ready_.empty() || before(pending_.front(), ready_.front()))) {
      std::pop_heap(pending_.begin(), pending_.end(), later);
      Entry e = pending_.back();
      pending_.pop_back();
      e.value = cost(e.feed.state);
      if (e.value < kInf) {
        ready_.push_back(e);
        std::push_heap(ready_.begin(), ready_.end(), later);
      }
    }
    if (ready_.empty()) return std::nullopt;
    std::pop_heap(ready_.begin(), ready_.end(), later);
    const Feed f = ready_.back().feed;
    ready_.pop_back();
    return f;
  }

 private:
  struct Entry {
    Feed feed;
    double value;  ///< pending: the lower bound; ready: the cost
    std::uint32_t order;
  };
  static bool before(const Entry& a, const Entry& b) {
    return a.value < b.value || (a.value == b.value && a.order < b.order);
  }
  static bool after(const Entry& a, const Entry& b) { return before(b, a); }

  std::vector<Feed> existing_;
  std::vector<Entry> pending_, ready_;
  std::size_t nextExisting_ = 0, offered_ = 0;
  bool heaped_ = false;
};

}  // namespace sbcorla::detail
