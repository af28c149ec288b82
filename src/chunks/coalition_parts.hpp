#pragma once
// Which parts of a coalition are harvested as templates (coalition.cpp). A part is the goals
// of a subset of the coalition's served robots with everything they need; only connected
// parts are kept, since a part that falls apart is the union of smaller parts, which are
// harvested themselves and can be laid one by one.
//
// Large coalitions have parts of up to three served robots. Enumerating every subset is
// cubic, and most subsets are alike: robots whose plans use the same instances of others
// and whose own instances feed nobody else ("twins") can replace one another in any part
// without changing its template, except through the order of their ids, which the builder
// uses to pick the next robot it has not reached. So one subset is built per multiset of
// twin classes and per order of those classes by id that some subset has.

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"
#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::detail {

/// Per solution node, its feeders (from, type); per robot, its goal edges (from, type).
using FeedLists = std::vector<std::vector<std::pair<std::uint32_t, TypeId>>>;

/// The connected parts of one coalition, one subset per set of alike subsets.
class CoalitionParts {
 public:
  /// `served`: the coalition's robots with goals, ascending.
  CoalitionParts(const Problem& problem, const TeamSolution& solution, const FeedLists& feeders,
                 const FeedLists& goalsOf, std::vector<RobotId> served);

  /// Calls `visit` with the robots (ascending) of each part to build: with up to six served
  /// robots every connected subset, else every connected subset of up to three robots, one
  /// per twin-class multiset and order (the whole coalition is left to the caller).
  void forEach(const std::function<void(const std::vector<RobotId>&)>& visit) const;

  /// Every subset of the sizes forEach() takes, connected or not (the reference).
  void forEachSubset(const std::function<void(const std::vector<RobotId>&)>& visit) const;

  /// Coalitions with up to this many served robots give every connected subset.
  static constexpr std::size_t kAllPartsUpTo = 6;
  /// Larger ones give connected subsets of up to this many robots.
  static constexpr std::size_t kPartSize = 3;

  [[nodiscard]] std::size_t classCount() const { return members_.size(); }

 private:
  [[nodiscard]] bool adjacent(std::size_t a, std::size_t b) const;  // indexes into served_
  [[nodiscard]] bool connected(const std::vector<std::size_t>& picked) const;
  void subsets(std::size_t largest, const std::function<void(const std::vector<std::size_t>&)>& visit) const;
  void visitOrders(std::vector<std::uint32_t> classes,
                   const std::function<void(const std::vector<RobotId>&)>& visit) const;

  std::vector<RobotId> served_;
  std::vector<std::vector<RobotId>> robotsOf_;    ///< per served robot: every robot its part involves, ascending
  std::vector<std::vector<RobotId>> members_;     ///< per class, ascending
  std::vector<std::vector<std::uint32_t>> near_;  ///< per class: the other classes it overlaps, ascending
  std::vector<char> selfNear_;                    ///< per class: two of its members overlap
};

/// How harvestCoalitions enumerates parts: one per set of alike connected subsets, or every
/// subset, built, with the templates that fall apart left out (the reference the tests
/// compare against).
enum class PartSearch { OnePerShape, EverySubset };

std::vector<CoalitionTemplate> harvestCoalitions(const Problem& problem, const TeamSolution& solution,
                                                 PartSearch search);

}  // namespace sbcorla::detail
