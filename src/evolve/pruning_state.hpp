#pragma once
// The states EL's pruning derives, the partners of a group of them, and their keys
// (private to src/evolve).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>

#include "sbcorla/model/ids.hpp"

namespace sbcorla::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An instance to derive: genome node, partner (kNoId when not relational), links allowed
/// on any path below it.
struct State {
  std::uint32_t node;
  RobotId partner;
  std::uint8_t budget;
};

/// The partners of one feed's candidate states: one robot (kNoId for a node that takes
/// none), the robots set in a bit row, or every robot of [0, count) but one.
struct Partners {
  enum class Kind : std::uint8_t { One, Bits, AllBut };
  Kind kind = Kind::One;
  RobotId robot = kNoId;  ///< One: the partner; AllBut: the robot left out
  const std::uint64_t* bits = nullptr;
  std::uint32_t count = 1;  ///< Bits: words in the row; AllBut: robots in the team

  static Partners one(RobotId p) { return {Kind::One, p, nullptr, 1}; }
  /// Robot j when bit j % 64 of words[j / 64] is set.
  static Partners set(std::span<const std::uint64_t> words) {
    return {Kind::Bits, kNoId, words.data(), static_cast<std::uint32_t>(words.size())};
  }
  static Partners allBut(RobotId skip, RobotId robots) { return {Kind::AllBut, skip, nullptr, robots}; }

  [[nodiscard]] bool empty() const {
    if (kind == Kind::One) return false;
    if (kind == Kind::Bits) return std::all_of(bits, bits + count, [](std::uint64_t w) { return w == 0; });
    return count == 0 || (count == 1 && robot == 0);
  }
  /// Calls f(partner) in ascending order while it returns true.
  template <class F>
  void forEach(F&& f) const {
    if (kind == Kind::One) {
      f(robot);
    } else if (kind == Kind::Bits) {
      for (std::uint32_t w = 0; w < count; ++w)
        for (std::uint64_t b = bits[w]; b; b &= b - 1)
          if (!f(static_cast<RobotId>(w * 64 + static_cast<unsigned>(__builtin_ctzll(b))))) return;
    } else {
      for (RobotId p = 0; p < count; ++p)
        if (p != robot && !f(p)) return;
    }
  }
};

inline std::uint64_t partnerCode(RobotId p) { return p == kNoId ? 0xFFFFFFu : p; }
inline std::uint64_t instanceKey(const State& s) { return (std::uint64_t{s.node} << 24) | partnerCode(s.partner); }
inline std::uint64_t stateKey(const State& s) { return (instanceKey(s) << 8) | s.budget; }
inline std::uint64_t demandKey(std::uint32_t consumer, std::size_t slot, std::uint8_t budget) {
  return (std::uint64_t{consumer} << 16) | (std::uint64_t{static_cast<std::uint8_t>(slot)} << 8) | budget;
}

}  // namespace sbcorla::detail
