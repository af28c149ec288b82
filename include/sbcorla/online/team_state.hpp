#pragma once
/// @file team_state.hpp
/// @brief A team that changes while it works: its catalog (sensors, information types,
/// schemas, limits) stays, robots join and leave, sensors fail and are repaired, the task
/// changes. Each change rebuilds the Problem the planner sees; robots keep their string ids.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sbcorla/model/task.hpp"

namespace sbcorla {

/// @brief One robot as the session knows it: what it was built with and what works now.
struct OnlineRobot {
  std::string id;
  std::vector<std::string> sensors;  ///< as declared (names)
  std::string typeLabel;             ///< as declared, may be empty
  std::set<std::string> failed;      ///< sensors out of order now
};

/// @brief The changing team and task. Every mutator throws std::invalid_argument naming
/// the robot, sensor or type that does not fit, and leaves the state unchanged.
class TeamState {
 public:
  /// @brief Starts from a problem: its catalog, its robots and its task.
  explicit TeamState(const Problem& initial);

  void addRobot(OnlineRobot robot);
  void removeRobot(const std::string& id);
  void failSensor(const std::string& robot, const std::string& sensor);
  void repairSensor(const std::string& robot, const std::string& sensor);
  /// @brief Replaces the task's required types (names) and, when given, its min_success.
  void setTask(const std::vector<std::string>& required, std::optional<double> minSuccess);

  [[nodiscard]] const std::vector<OnlineRobot>& robots() const { return robots_; }
  [[nodiscard]] const OnlineRobot* findRobot(const std::string& id) const;
  /// @brief The problem of the team as it is now (estimates empty). A robot with failed
  /// sensors has the working ones only, and a type of its own ("<type>-without-<sensor>").
  [[nodiscard]] Problem problem() const;
  /// @brief The catalog: sensors, types and schemas of the initial team, without robots.
  [[nodiscard]] const Team& catalog() const { return catalog_; }
  [[nodiscard]] const Task& task() const { return task_; }

 private:
  Problem build(const std::vector<OnlineRobot>& robots, const Task& task) const;
  OnlineRobot& robot(const std::string& id);
  OnlineRobot& robotWith(const std::string& id, const std::string& sensor);  ///< which has `sensor`
  SensorId sensorId(const std::string& name) const;

  Team catalog_;
  Task task_;
  std::vector<OnlineRobot> robots_;
};

}  // namespace sbcorla
