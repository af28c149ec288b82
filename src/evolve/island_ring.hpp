#pragma once
// What every process decides alike from the islands' reports at a synchronisation point
// (private to src/evolve): whether the run stops and why, and where the emigrants go.

#include <optional>
#include <string>
#include <vector>

#include "sbcorla/evolve/island_exchange.hpp"

namespace sbcorla::detail {

/// The joint decision at a synchronisation point.
struct IslandVerdict {
  bool stop = false;
  StopReason stoppedBy = StopReason::Completed;
  std::string why;  ///< the solution file's `stop`: "all robots served", "no improvement", ...
};

/// Stops when the termination stopped an island (the lowest's reason), when an island
/// served every robot (stop_when_complete), or when every island stopped itself ("generations"
/// when all reached -g, else "no improvement"). Reports are in island order.
IslandVerdict decide(const std::vector<IslandReport>& reports);

/// Throws std::logic_error unless `reports` holds islands 0..islands-1 once each, in order.
void checkReports(const std::vector<IslandReport>& reports, int islands);

/// The island the emigrants of island `from` go to: the next of the ring.
inline std::uint32_t ringSuccessor(std::uint32_t from, int islands) {
  return (from + 1) % static_cast<std::uint32_t>(islands);
}

}  // namespace sbcorla::detail
