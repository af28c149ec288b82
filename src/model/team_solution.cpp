#include "sbcorla/model/team_solution.hpp"

#include <algorithm>

#include "sbcorla/model/team.hpp"

namespace sbcorla {

std::uint32_t TeamSolution::add(const SchemaInstance& node) {
  nodes.push_back(node);
  if (!labels.empty()) labels.push_back("n" + std::to_string(nodes.size() - 1));
  return static_cast<std::uint32_t>(nodes.size() - 1);
}

std::string TeamSolution::name(const Team& team, NodeRef ref) const {
  if (ref.isGoal()) {
    if (ref.index < team.robotCount()) return "goal:" + team.robot(ref.index).id;
    return "goal:#" + std::to_string(ref.index);
  }
  if (ref.index < labels.size()) return labels[ref.index];
  return "n" + std::to_string(ref.index);
}

std::string TeamSolution::describe(const Team& team, std::uint32_t node) const {
  std::string out = name(team, NodeRef::instance(node));
  if (node >= nodes.size()) return out;
  const SchemaInstance& n = nodes[node];
  auto robotName = [&](RobotId r) { return r < team.robotCount() ? team.robot(r).id : std::string("?"); };
  out += " (" + robotName(n.robot) + " ";
  out += n.schema < team.schemas().size() ? team.schema(n.schema).name : std::string("?");
  if (n.role != Role::None) out += " " + std::string(roleName(n.role));
  if (n.about != kNoId) out += " about " + robotName(n.about);
  out += ")";
  return out;
}

}  // namespace sbcorla
