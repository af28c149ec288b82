#pragma once
// The states EL's pruning derives, the partners of a group of them, and their keys
// (private to src/evolve).

#include <cstdint>
#include <limits>
#include <vector>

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
/// none), a list of robots, or every robot of [0, count) but one.
struct Partners {
  enum class Kind : std::uint8_t { One, List, AllBut };
  Kind kind = Kind::One;
  RobotId robot = kNoId;  ///< One: the partner; AllBut: the robot left out
  const RobotId* robots = nullptr;
  std::uint32_t count = 1;  ///< List: its length; AllBut: robots in the team

  static Partners one(RobotId p) { return {Kind::One, p, nullptr, 1}; }
  static Partners list(const RobotId* robots, std::uint32_t count) { return {Kind::List, kNoId, robots, count}; }
  static Partners allBut(RobotId skip, RobotId robots) { return {Kind::AllBut, skip, nullptr, robots}; }

  [[nodiscard]] bool empty() const {
    if (kind == Kind::One) return false;
    if (kind == Kind::List) return count == 0;
    return count == 0 || (count == 1 && robot == 0);
  }
  /// Calls f(partner) in order while it returns true.
  template <class F>
  void forEach(F&& f) const {
    if (kind == Kind::One) {
      f(robot);
    } else if (kind == Kind::List) {
      for (std::uint32_t i = 0; i < count && f(robots[i]); ++i) {
      }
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
