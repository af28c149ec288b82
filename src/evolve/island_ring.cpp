#include "island_ring.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

std::vector<IslandReport> LocalIslandExchange::exchange(std::vector<IslandReport> mine) {
  std::sort(mine.begin(), mine.end(), [](const IslandReport& a, const IslandReport& b) { return a.island < b.island; });
  return mine;
}

std::vector<std::uint32_t> ownedIslands(int islands, int processes, int process) {
  std::vector<std::uint32_t> owned;
  for (int i = process; i < islands; i += std::max(1, processes)) owned.push_back(static_cast<std::uint32_t>(i));
  return owned;
}

namespace detail {

IslandVerdict decide(const std::vector<IslandReport>& reports) {
  for (const IslandReport& r : reports)
    if (r.status == IslandStatus::Stopped) return {true, r.stoppedBy, std::string(stopReasonName(r.stoppedBy))};
  for (const IslandReport& r : reports)
    if (r.status == IslandStatus::Complete) return {true, StopReason::Completed, "all robots served"};
  if (std::any_of(reports.begin(), reports.end(),
                  [](const IslandReport& r) { return r.status == IslandStatus::Running; }))
    return {};
  const bool allGenerations = std::all_of(reports.begin(), reports.end(),
                                          [](const IslandReport& r) { return r.status == IslandStatus::Generations; });
  return {true, StopReason::Completed, allGenerations ? "generations" : "no improvement"};
}

void checkReports(const std::vector<IslandReport>& reports, int islands) {
  bool ok = reports.size() == static_cast<std::size_t>(islands);
  for (std::size_t i = 0; ok && i < reports.size(); ++i) ok = reports[i].island == i;
  if (!ok)
    throw std::logic_error(
        fmt::format("internal: the island exchange returned {} reports for {} islands, not one per island in order",
                    reports.size(), islands));
}

}  // namespace detail

}  // namespace sbcorla
