#pragma once
// Visiting candidates by ascending bound without sorting them all (private to src/evolve).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sbcorla::detail {

/// Calls visit(i) for the items of [first, last) of `items` by ascending `bound`, ties by
/// ascending `order` (so as a stable sort by bound would), while more(bound) holds; the
/// first item for which it does not ends the visit. visit may grow `items` beyond `last`.
///
/// Few items are sorted by insertion. Of many, the visit mostly ends early (a search
/// stops once no bound left can beat the best found), so they are visited tier by tier,
/// a tier being the items of the least bound not visited yet, in place: one scan each;
/// after kTiers tiers the rest is sorted once, so the cost stays O(n log n).
template <class Item, class More, class Visit>
void visitAscending(std::vector<Item>& items, std::size_t first, std::size_t last, More&& more, Visit&& visit) {
  constexpr std::size_t kFew = 16;
  constexpr int kTiers = 8;
  const auto begin = [&] { return items.begin() + static_cast<std::ptrdiff_t>(first); };
  const auto end = [&] { return items.begin() + static_cast<std::ptrdiff_t>(last); };
  if (last - first <= kFew) {
    for (std::size_t i = first + 1; i < last; ++i)
      for (std::size_t j = i; j > first && items[j].bound < items[j - 1].bound; --j) std::swap(items[j], items[j - 1]);
    for (std::size_t i = first; i < last && more(items[i].bound); ++i) visit(i);
    return;
  }
  double below = 0;  // every bound visited so far is at most this
  bool any = false;
  for (int tier = 0; tier < kTiers; ++tier) {
    bool found = false;
    double least = 0;
    for (std::size_t i = first; i < last; ++i) {
      const double b = items[i].bound;
      if ((!any || b > below) && (!found || b < least)) {
        least = b;
        found = true;
      }
    }
    if (!found || !more(least)) return;
    for (std::size_t i = first; i < last; ++i) {
      if (items[i].bound != least) continue;
      if (!more(least)) return;
      visit(i);
    }
    below = least;
    any = true;
  }
  std::sort(begin(), end(), [](const Item& a, const Item& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.order < b.order);
  });
  for (std::size_t i = first; i < last; ++i) {
    if (items[i].bound <= below) continue;
    if (!more(items[i].bound)) return;
    visit(i);
  }
}

}  // namespace sbcorla::detail
