#pragma once
/// @file coalition.hpp
/// @brief Coalition chunks (the third level): a coalition of a solution is a set of robots
/// joined by links, by relational instances (`about`) or by goal edges, with every schema
/// instance and link among them. Harvested as a robot-independent template (roles, what each
/// role needs of a robot, the links between roles, which roles get which outputs, cost), it
/// can be laid onto any robots that can play its roles: a coalition touches nothing outside
/// itself, so templates on disjoint robots never interfere.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/chunks/chunk.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla {

/// @brief A goal edge of a template: node `node` gives role `robot` its `info`.
struct CoalitionGoal {
  std::uint16_t node = 0;
  ChunkRole robot = kChunkSelf;
  std::string info;
  friend bool operator==(const CoalitionGoal&, const CoalitionGoal&) = default;
};

/// @brief A coalition template. `graph` holds the roles' robot types, the nodes and the
/// edges between nodes (no output edge), the cost (node costs plus each (role, sensor) once)
/// and the fingerprint of the definitions, as a first-level chunk does (so capability.hpp
/// applies to it); its `outputType` is empty. Roles and nodes are numbered by a fixed
/// traversal from the role that minimises the key, so equal coalitions have equal keys.
struct CoalitionTemplate {
  FirstLevelChunk graph;
  std::vector<CoalitionGoal> goals;  ///< sorted by (robot, info)

  [[nodiscard]] std::size_t robotCount() const { return graph.robotCount(); }
  /// @brief Roles that get at least one output.
  [[nodiscard]] std::size_t servedCount() const;
  [[nodiscard]] double cost() const { return graph.cost; }
  /// @brief A canonical text of everything but the cost.
  [[nodiscard]] std::string key() const;
};

/// @brief The rule `t` breaks, as a message, or nullopt for a template harvesting could have
/// made: no output type and no output edge (its outputs are its goals); at least one goal,
/// each from a node that exists on the role it gives (goals never cross roles), each
/// (role, type) once, types not empty; and the graph's rules of chunkDefect (chunk.hpp):
/// names, cost, fingerprint, nodes on roles that exist, edges between nodes that exist,
/// none from a node to itself, no cycle, every node on a path to some goal. A template need
/// not be connected (an older sbcorla harvested parts that fall apart). Every reader of
/// templates (JSON, the text format, a repository's rows) refuses one that breaks a rule.
std::optional<std::string> coalitionDefect(const CoalitionTemplate& t);

/// @brief The distinct coalition templates of a valid solution (throws
/// std::invalid_argument for an invalid one), largest first, then by key: every coalition
/// and its connected parts (the goals of a subset of its served robots with everything they
/// need, whose robots are joined by it; every such subset of a coalition of up to 6 served
/// robots, else the whole and every such subset of up to 3). A part that falls apart is left
/// out: it is the union of smaller parts. Instances that feed no goal are left out. Alike
/// subsets are built once, so the time grows with the distinct parts, not with the subsets.
std::vector<CoalitionTemplate> harvestCoalitions(const Problem& problem, const TeamSolution& solution);

/// @brief JSON of a template (`sbcorla-chunks/1`'s `coalitions` section) and back; throws
/// std::invalid_argument naming the bad field.
nlohmann::ordered_json coalitionToJson(const CoalitionTemplate& c);
CoalitionTemplate coalitionFromJson(const nlohmann::json& j);

/// @brief A compact one-line text of a template (the repository's storage: parsed ten times
/// faster than JSON), and back; throws std::invalid_argument for a malformed text.
std::string coalitionToText(const CoalitionTemplate& c);
CoalitionTemplate coalitionFromText(std::string_view text);

}  // namespace sbcorla
