#pragma once
// The memo of EL's pruning: derivation costs by dense index, with a hash map for keys
// that have none (private to src/evolve).

#include <cstdint>
#include <limits>
#include <vector>

#include "derivation_cost.hpp"
#include "flat_memo.hpp"

namespace sbcorla::detail {

/// Eval by a dense index the caller computes (kNoIndex: none, then by its 64-bit key).
/// A dense entry is 16 bytes and the cuts of the few results that have any live in a
/// side pool: the pruner looks up tens of thousands of states per individual, and with
/// whole Evals in hashed slots those lookups were cache misses that dominated its time.
/// Entries of one node are adjacent, so visiting a node's partners in turn stays local.
/// Cleared in O(1) by a stamp, as FlatMemo.
class EvalMemo {
 public:
  static constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();

  /// @brief Room for dense indices [0, size); forgets everything.
  void resize(std::size_t size) {
    entries_.assign(size, Entry{});
    stamp_ = 1;
    pool_.clear();
    fallback_.clear();
  }
  void clear() {
    pool_.clear();
    fallback_.clear();
    if (++stamp_ == 0) {  // wrapped: really clear
      for (Entry& e : entries_) e.stamp = 0;
      stamp_ = 1;
    }
  }
  /// @brief A result found: its cost, cuts and support (null: none), valid until the next put.
  struct Hit {
    bool found = false;
    double cost = 0;
    const Deps* deps = nullptr;
    const Support* support = nullptr;
    [[nodiscard]] Eval eval() const {
      Eval e{cost, {}, {}};
      if (deps) e.deps = *deps;
      if (support) e.support = *support;
      return e;
    }
  };
  [[nodiscard]] Hit find(std::size_t index, std::uint64_t key) const {
    if (index == kNoIndex) {
      const Eval* e = fallback_.find(key);
      return e ? Hit{true, e->cost, &e->deps, &e->support} : Hit{};
    }
    const Entry& e = entries_[index];
    if (e.stamp != stamp_) return Hit{};
    if (e.extra == 0) return {true, e.cost, nullptr, nullptr};
    const Extra& x = pool_[e.extra - 1];
    return {true, e.cost, &x.deps, &x.support};
  }
  void put(std::size_t index, std::uint64_t key, const Eval& value) {
    if (index == kNoIndex) {
      fallback_.put(key, value);
      return;
    }
    Entry& e = entries_[index];
    e.cost = value.cost;
    e.stamp = stamp_;
    if (value.deps.empty() && value.support.empty()) {
      e.extra = 0;
    } else {
      pool_.push_back({value.deps, value.support});
      e.extra = static_cast<std::uint32_t>(pool_.size());
    }
  }

 private:
  struct Entry {
    double cost = 0;
    std::uint32_t stamp = 0;
    std::uint32_t extra = 0;  ///< 0: no cuts and no support, else 1 + index into pool_
  };
  struct Extra {
    Deps deps;
    Support support;
  };
  std::vector<Entry> entries_;
  std::vector<Extra> pool_;
  FlatMemo<Eval> fallback_;
  std::uint32_t stamp_ = 1;
};

}  // namespace sbcorla::detail
