#include "link_senders.hpp"

#include <algorithm>
#include <array>

namespace sbcorla::detail {

namespace {

/// Transposes a 64 x 64 bit matrix in place: bit j of a[i] becomes bit i of a[j].
void transpose64(std::array<std::uint64_t, 64>& a) {
  std::uint64_t m = 0x00000000FFFFFFFFULL;
  for (unsigned j = 32; j != 0; j >>= 1, m ^= (m << j)) {
    for (unsigned k = 0; k < 64; k = ((k | j) + 1) & ~j) {
      const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
      a[k] ^= t << j;
      a[k | j] ^= t;
    }
  }
}

}  // namespace

LinkSenders::LinkSenders(const GenomeSpace& space) : space_(space) {
  robots_ = space.problem().team.robotCount();
  words_ = (robots_ + 63) / 64;
  blocks_ = words_;
  receivers_.assign(blocks_ * 64 * words_, 0);
  senders_.assign(blocks_ * 64 * words_, 0);
  for (std::uint32_t c = space.linkBegin(); c < space.connectionCount(); ++c) {
    const Connection& conn = space.connection(c);
    const RobotId to = space.node(conn.to).robot;
    const RobotId from = space.node(conn.from).robot;
    linkTo_.push_back(to);
    if (runs_.empty() || space.connection(runs_.back().first).from != conn.from) runs_.push_back({c, c, from, true});
    Run& run = runs_.back();
    const std::uint32_t k = c - run.first;
    run.dense = run.dense && to == (k < from ? k : k + 1);
    run.last = c + 1;
  }
  for (Run& run : runs_) run.dense = run.dense && run.last - run.first + 1 == robots_;
}

// ORs genome bits [first, first + count) into row bits [at, at + count).
void LinkSenders::orBits(std::uint64_t* row, std::uint32_t at, const Genome& genome, std::uint32_t first,
                         std::uint32_t count) const {
  for (std::uint32_t done = 0; done < count;) {
    const unsigned take = std::min<std::uint32_t>(64, count - done);
    const std::uint64_t bits = genome.bits(first + done, take);
    const std::uint32_t to = at + done;
    row[to >> 6] |= bits << (to & 63);
    if ((to & 63) != 0 && (to & 63) + take > 64) row[(to >> 6) + 1] |= bits >> (64 - (to & 63));
    done += take;
  }
}

void LinkSenders::read(const Genome& genome) {
  std::fill(receivers_.begin(), receivers_.end(), 0);
  for (const Run& run : runs_) {
    std::uint64_t* row = receivers_.data() + std::size_t{run.from} * words_;
    if (run.dense) {  // receivers [0, from) and (from, n): two slices around the gap
      orBits(row, 0, genome, run.first, run.from);
      orBits(row, run.from + 1, genome, run.first + run.from, run.last - run.first - run.from);
    } else {
      genome.forEachIn(run.first, run.last, [&](std::uint32_t c) {
        const RobotId to = linkTo_[c - space_.linkBegin()];
        row[to >> 6] |= std::uint64_t{1} << (to & 63);
      });
    }
  }
  // senders = receivers transposed, block by block.
  std::array<std::uint64_t, 64> block{};
  for (std::size_t rb = 0; rb < blocks_; ++rb)      // senders 64 rb ...
    for (std::size_t cb = 0; cb < blocks_; ++cb) {  // receivers 64 cb ...
      for (std::size_t t = 0; t < 64; ++t) block[t] = receivers_[(rb * 64 + t) * words_ + cb];
      transpose64(block);
      for (std::size_t t = 0; t < 64; ++t) senders_[(cb * 64 + t) * words_ + rb] = block[t];
    }
}

}  // namespace sbcorla::detail
