#include "sbcorla/chunks/coalition_roles.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "sbcorla/chunks/capability.hpp"

namespace sbcorla {

std::string coalitionRolesText(const CoalitionTemplate& c) {
  std::vector<char> served(c.robotCount(), 0);
  for (const CoalitionGoal& g : c.goals) served[g.robot] = 1;
  std::string text;
  for (std::size_t r = 0; r < c.robotCount(); ++r)
    text +=
        (r ? ";" : "") + std::string(served[r] ? "*" : "") + capabilitySignature(c.graph, static_cast<ChunkRole>(r));
  return text;
}

std::string coalitionTypesText(const CoalitionTemplate& c) {
  std::string text;
  for (const auto& type : c.graph.robotTypes) text += (text.empty() ? "" : " ") + type;
  return text;
}

bool everyServedRoleGetsAll(const CoalitionTemplate& c) {
  std::set<std::string> all;
  std::vector<std::set<std::string>> got(c.robotCount());
  for (const CoalitionGoal& g : c.goals) {
    all.insert(g.info);
    got[g.robot].insert(g.info);
  }
  return std::all_of(got.begin(), got.end(), [&](const auto& types) { return types.empty() || types == all; });
}

}  // namespace sbcorla
