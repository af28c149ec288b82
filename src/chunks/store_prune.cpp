// The rules of LearnedStore::prune: dominated chunks, then the least useful beyond a
// capacity, never the last chunk of an (output type, receiver's signature) pair.

#include "store_prune.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace sbcorla {

namespace {

constexpr double kCostTolerance = 1e-9;

std::string joined(const std::vector<std::string>& signatures) {
  std::string text;
  for (const std::string& s : signatures) text += s + '\n';  // a needs text holds no raw newline (JSON)
  return text;
}

}  // namespace

PruneResult choosePruned(const std::vector<PruneRow>& all, std::optional<std::size_t> capacity,
                         std::vector<bool>& removed) {
  removed.assign(all.size(), false);
  PruneResult r;

  // 1. Domination within (output, fingerprint, role signatures).
  std::map<std::tuple<std::string, std::string, std::string>, double> cheapest;
  for (const PruneRow& row : all) {
    const auto group = std::tuple(row.outputType, row.fingerprint, joined(row.signatures));
    const auto [it, added] = cheapest.try_emplace(group, row.cost);
    if (!added) it->second = std::min(it->second, row.cost);
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    const PruneRow& row = all[i];
    const double best = cheapest.at(std::tuple(row.outputType, row.fingerprint, joined(row.signatures)));
    if (row.cost > best + kCostTolerance * std::max(1.0, std::abs(best))) {
      removed[i] = true;
      r.dominated.push_back(row.key);
    }
  }

  // 2. Beyond the capacity, least useful first, keeping each pair's last chunk.
  std::size_t left = all.size() - r.dominated.size();
  if (capacity && left > *capacity) {
    std::map<std::pair<std::string, std::string>, std::size_t> perPair;
    const auto pairOf = [](const PruneRow& row) {
      return std::pair(row.outputType, row.signatures.empty() ? std::string() : row.signatures.front());
    };
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (!removed[i]) {
        ++perPair[pairOf(all[i])];
        order.push_back(i);
      }
    // Least useful first: fewer uses, fewer harvests, older last use, higher cost, newer row.
    const auto usefulness = [&](std::size_t i) {
      const PruneRow& row = all[i];
      return std::tuple(row.usage.used, row.usage.harvested, row.usage.lastUsed, -row.cost, -row.id);
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return usefulness(a) < usefulness(b); });
    for (const std::size_t i : order) {
      if (left <= *capacity) break;
      std::size_t& n = perPair[pairOf(all[i])];
      if (n <= 1) continue;  // the only way left to serve this pair
      --n;
      --left;
      removed[i] = true;
      r.overflow.push_back(all[i].key);
    }
    r.protectedKept = left > *capacity ? left - *capacity : 0;
  }
  r.kept = left;
  return r;
}

}  // namespace sbcorla
