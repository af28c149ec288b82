#include "team_orbits.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>

namespace sbcorla::detail {

RobotOrbits robotOrbits(const Team& team) {
  RobotOrbits o;
  std::map<std::vector<SensorId>, std::uint32_t> index;
  o.of.reserve(team.robotCount());
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    const auto [it, added] = index.try_emplace(team.robot(r).sensors, static_cast<std::uint32_t>(o.members.size()));
    if (added) o.members.emplace_back();
    o.of.push_back(it->second);
    o.members[it->second].push_back(r);
  }
  // Orbits by communication schema, then the pairs each schema links (formation teams have
  // a schema per pair of neighbours: a thousand orbits, each linked to two).
  std::map<SchemaId, std::vector<std::uint32_t>> bySchema;
  for (std::uint32_t k = 0; k < o.members.size(); ++k)
    for (SchemaId s : team.schemasOf(o.members[k].front()))
      if (team.schema(s).isCommunication()) bySchema[s].push_back(k);
  std::vector<std::set<std::uint32_t>> linked(o.members.size());
  for (const auto& [schema, orbits] : bySchema)
    for (std::uint32_t a : orbits)
      for (std::uint32_t b : orbits)
        if (a != b) linked[a].insert(b);
  for (const auto& l : linked) o.linked.emplace_back(l.begin(), l.end());
  return o;
}

namespace {

/// The orbits from which a robot can own a node upstream of a goal of orbit `target`: a
/// chain of at most MSS - 1 links, each between robots sharing a communication schema.
std::vector<char> orbitsInReach(const Team& team, const RobotOrbits& orbits, std::uint32_t target) {
  std::vector<char> reached(orbits.members.size(), 0);
  reached[target] = 1;
  std::vector<std::uint32_t> frontier{target};
  for (int depth = 1; depth < team.limits().maxSubteam && !frontier.empty(); ++depth) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t a : frontier)
      for (std::uint32_t b : orbits.linked[a])
        if (!reached[b]) reached[b] = 1, next.push_back(b);
    frontier = std::move(next);
  }
  return reached;
}

}  // namespace

ReducedTeam reducedTeamFor(const Problem& problem, const RobotOrbits& orbits, RobotId j) {
  const Team& team = problem.team;
  const std::vector<char> reach = orbitsInReach(team, orbits, orbits.of[j]);
  const std::size_t others = static_cast<std::size_t>(std::max(0, team.limits().maxSubteam - 1));
  std::vector<RobotId> kept{j};
  for (std::size_t o = 0; o < orbits.members.size(); ++o) {
    if (!reach[o]) continue;
    std::size_t taken = 0;
    for (RobotId r : orbits.members[o])
      if (r != j && taken < others) kept.push_back(r), ++taken;
  }
  std::sort(kept.begin(), kept.end());

  ReducedTeam out;
  Team& t = out.problem.team;
  t.setName(team.name());
  t.setLimits(team.limits());
  for (const Sensor& s : team.sensors()) t.addSensor(s);
  for (const InfoType& i : team.infoTypes()) t.addInfoType(i);
  for (const Schema& s : team.schemas()) t.addSchema(s);
  for (RobotId r : kept) {
    if (r == j) out.robot = static_cast<RobotId>(out.original.size());
    Robot copy = team.robot(r);
    copy.type.clear();
    t.addRobot(std::move(copy));
    out.original.push_back(r);
  }
  // The stand-in for robots that are only talked about: no sensors, a name no robot has.
  std::string name = "orbit-stand-in";
  while (team.findRobot(name)) name += "-";
  t.addRobot(Robot{name, {}, {}, {}});
  out.original.push_back(kNoId);
  out.problem.task = problem.task;
  return out;
}

}  // namespace sbcorla::detail
