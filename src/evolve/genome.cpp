#include "sbcorla/evolve/genome.hpp"

#include <bit>
#include <stdexcept>
#include <utility>

namespace sbcorla {

std::size_t Genome::count() const {
  std::size_t n = 0;
  for (std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::uint32_t Genome::nth(std::size_t k) const {
  for (std::size_t w = 0; w < words_.size(); ++w) {
    const auto here = static_cast<std::size_t>(std::popcount(words_[w]));
    if (k >= here) {
      k -= here;
      continue;
    }
    std::uint64_t bits = words_[w];
    for (; k > 0; --k) bits &= bits - 1;
    return static_cast<std::uint32_t>(w * 64 + static_cast<unsigned>(std::countr_zero(bits)));
  }
  throw std::out_of_range("Genome::nth: index beyond the present connections");
}

void Genome::assignRange(const Genome& source, std::uint32_t first, std::uint32_t last) {
  if (first >= last) return;
  const std::size_t lastWord = (last - 1) >> 6;
  for (std::size_t w = first >> 6; w <= lastWord; ++w) {
    const std::uint64_t mask = rangeMask(w, first, last);
    words_[w] = (words_[w] & ~mask) | (source.words_[w] & mask);
  }
}

Genome Genome::fromWords(std::size_t connections, std::vector<std::uint64_t> words) {
  if (words.size() != (connections + 63) / 64)
    throw std::invalid_argument("Genome::fromWords: the number of words does not fit the connections");
  // Bits past the last connection would make equal genomes compare unequal.
  if (connections % 64 != 0 && (words.back() >> (connections % 64)) != 0)
    throw std::invalid_argument("Genome::fromWords: a bit past the last connection is set");
  Genome g;
  g.words_ = std::move(words);
  g.size_ = connections;
  return g;
}

std::uint64_t Genome::hash() const {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ size_;
  for (std::uint64_t w : words_) {
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  return h;
}

std::vector<std::uint32_t> Genome::ids() const {
  std::vector<std::uint32_t> out;
  forEach([&](std::uint32_t c) { out.push_back(c); });
  return out;
}

Genome randomGenome(const GenomeSpace& space, double connectRate, double csConnectRate, Rng& rng,
                    const std::function<bool()>& stop) {
  constexpr std::uint32_t kPollEvery = 1u << 16;  // about a millisecond of draws
  Genome g(space.connectionCount());
  for (std::uint32_t c = 0; c < space.connectionCount(); ++c) {
    if ((c & (kPollEvery - 1)) == 0 && c > 0 && stop && stop()) return g;
    if (rng.chance(c < space.linkBegin() ? connectRate : csConnectRate)) g.set(c);
  }
  return g;
}

std::pair<Genome, Genome> crossover(const GenomeSpace& space, const Genome& first, const Genome& second,
                                    std::uint32_t point) {
  if (point >= space.connectionCount()) throw std::out_of_range("crossover point beyond the genome space");
  Genome a = first;
  Genome b = second;
  const auto swap = [&](std::uint32_t c) {
    const bool fromFirst = first.has(c);
    a.assign(c, second.has(c));
    b.assign(c, fromFirst);
  };
  swap(point);
  // Downstream of S_j along the first parent's connections (uni-directional: nodes that
  // merely feed the region, like S3 -> S4 in Figure 4.1, are not part of it).
  std::vector<char> seen(space.nodeCount(), 0);
  std::vector<std::uint32_t> stack{space.connection(point).to};
  seen[stack.back()] = 1;
  const auto visit = [&](std::uint32_t c) {
    const std::uint32_t next = space.connection(c).to;
    if (!seen[next]) {
      seen[next] = 1;
      stack.push_back(next);
    }
  };
  while (!stack.empty()) {
    const std::uint32_t node = stack.back();
    stack.pop_back();
    const auto out = space.outgoing(node);
    if (out.empty()) continue;
    if (out.back() - out.front() + 1 == out.size()) {  // consecutive ids, as the space numbers them: by words
      a.assignRange(second, out.front(), out.back() + 1);
      b.assignRange(first, out.front(), out.back() + 1);
      first.forEachIn(out.front(), out.back() + 1, visit);
    } else {
      for (std::uint32_t c : out) {
        swap(c);
        if (first.has(c)) visit(c);
      }
    }
  }
  return {std::move(a), std::move(b)};
}

std::pair<Genome, Genome> crossover(const GenomeSpace& space, const Genome& first, const Genome& second, Rng& rng) {
  const std::size_t present = first.count();
  if (present == 0) return {first, second};
  return crossover(space, first, second, first.nth(rng.below(present)));
}

std::uint32_t mutate(const GenomeSpace& space, Genome& genome, Rng& rng) {
  if (space.connectionCount() == 0) return kNoId;
  const auto c = static_cast<std::uint32_t>(rng.below(space.connectionCount()));
  genome.flip(c);
  return c;
}

std::size_t deleteAlternateWays(const GenomeSpace& space, Genome& genome, Rng& rng) {
  std::size_t deleted = 0;
  std::vector<std::uint32_t> feeds;
  for (std::uint32_t node = 0; node < space.nodeCount(); ++node) {
    const auto in = space.incoming(node);
    // incoming() is grouped by type: one group per input of the node.
    for (std::size_t i = 0; i < in.size();) {
      const TypeId type = space.connection(in[i]).type;
      feeds.clear();
      for (; i < in.size() && space.connection(in[i]).type == type; ++i)
        if (genome.has(in[i])) feeds.push_back(in[i]);
      if (feeds.size() < 2) continue;
      const std::size_t keep = rng.below(feeds.size());
      for (std::size_t k = 0; k < feeds.size(); ++k)
        if (k != keep) genome.reset(feeds[k]);
      deleted += feeds.size() - 1;
    }
  }
  return deleted;
}

}  // namespace sbcorla
