#pragma once
/// @file success_estimates.hpp
/// @brief What the planner believes about how often each schema instance succeeds: the
/// declared `success` of each schema, replaced per (robot, schema) where execution taught
/// otherwise (accommodation, issue "online").

#include <cstdint>
#include <map>
#include <utility>

#include "sbcorla/model/ids.hpp"

namespace sbcorla {

class Team;

/// @brief Success probabilities per (robot, schema) that override the declared ones.
/// Empty means "as declared". Values are in (0, 1].
class SuccessEstimates {
 public:
  /// @brief Throws std::invalid_argument unless 0 < p <= 1.
  void set(RobotId robot, SchemaId schema, double p);
  void clear() { overrides_.clear(); }
  [[nodiscard]] bool empty() const { return overrides_.empty(); }
  /// @brief The estimate for an instance of `schema` on `robot`: the override, else the
  /// schema's declared success.
  [[nodiscard]] double of(const Team& team, RobotId robot, SchemaId schema) const;
  /// @brief The overrides, ordered by (robot, schema).
  [[nodiscard]] const std::map<std::pair<RobotId, SchemaId>, double>& overrides() const { return overrides_; }

 private:
  std::map<std::pair<RobotId, SchemaId>, double> overrides_;
};

}  // namespace sbcorla
