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
    cursor_ = 0;
    tiers_ = 0;
    inTier_ = visitedAny_ = sorted_ = false;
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
    // Ready feeds are a heap by (cost, order), the first first; pending ones come out as
    // a stable sort by bound would give them (orders are distinct and ascending).
    const auto later = [](const Entry& a, const Entry& b) { return after(a, b); };
    for (const Entry* p = nextPending(); p && (ready_.empty() || before(*p, ready_.front())); p = nextPending()) {
      Entry e = *p;
      ++cursor_;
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

  /// The pending feed of least (bound, order) not derived yet, or null. Pending feeds are
  /// visited tier by tier, a tier being those of the least bound left, in offer order: one
  /// scan each, and the first feeds handed out mostly come from the first tier. After
  /// kTiers tiers the rest is sorted once.
  const Entry* nextPending() {
    constexpr int kTiers = 8;
    if (sorted_) return cursor_ < pending_.size() ? &pending_[cursor_] : nullptr;
    for (;;) {
      if (!inTier_) {
        if (tiers_ == kTiers) {
          std::sort(pending_.begin(), pending_.end(), [](const Entry& a, const Entry& b) { return before(a, b); });
          cursor_ = static_cast<std::size_t>(std::upper_bound(pending_.begin(), pending_.end(), tier_,
                                                              [](double v, const Entry& e) { return v < e.value; }) -
                                             pending_.begin());
          sorted_ = true;
          return cursor_ < pending_.size() ? &pending_[cursor_] : nullptr;
        }
        bool found = false;
        double least = 0;
        for (const Entry& e : pending_)
          if ((!visitedAny_ || e.value > tier_) && (!found || e.value < least)) {
            least = e.value;
            found = true;
          }
        if (!found) return nullptr;
        tier_ = least;
        visitedAny_ = inTier_ = true;
        cursor_ = 0;
        ++tiers_;
      }
      for (; cursor_ < pending_.size(); ++cursor_)
        if (pending_[cursor_].value == tier_) return &pending_[cursor_];
      inTier_ = false;
    }
  }
  static bool before(const Entry& a, const Entry& b) {
    return a.value < b.value || (a.value == b.value && a.order < b.order);
  }
  static bool after(const Entry& a, const Entry& b) { return before(b, a); }

  std::vector<Feed> existing_;
  std::vector<Entry> pending_, ready_;
  std::size_t nextExisting_ = 0, offered_ = 0;
  std::size_t cursor_ = 0;  // into pending_: the next of the current tier (or of the sorted rest)
  double tier_ = 0;         // the current tier's bound; every bound below it has been visited
  int tiers_ = 0;
  bool inTier_ = false, visitedAny_ = false, sorted_ = false;
};

}  // namespace sbcorla::detail
