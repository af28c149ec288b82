#pragma once
/// @file online_event.hpp
/// @brief What an online session is told: robots join and leave, sensors fail and are
/// repaired, the task changes, execution outcomes come back. One JSON object per event
/// (the `online` command reads them as JSON lines); docs/online.md lists the fields.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/online/team_state.hpp"

namespace sbcorla {

/// @brief One outcome of executing an instance: named by its node in a plan ("n4", or its
/// index) or by robot and schema.
struct ExecutionOutcome {
  std::optional<std::uint32_t> node;
  std::string robot, schema;
  bool succeeded = true;
};

/// @brief An event of an online session.
struct OnlineEvent {
  enum class Kind : std::uint8_t { Join, Leave, SensorFailed, SensorRepaired, Task, Outcomes };
  Kind kind = Kind::Outcomes;
  OnlineRobot robot;                  ///< Join: the robot
  std::string robotId, sensor;        ///< Leave, SensorFailed, SensorRepaired
  std::vector<std::string> required;  ///< Task: the required types
  std::optional<double> minSuccess;   ///< Task: a new min_success, if given
  std::optional<std::uint64_t> plan;  ///< Outcomes: the plan version they come from (default: current)
  std::vector<ExecutionOutcome> outcomes;
};

/// @brief "join", "leave", "sensor_failed", "sensor_repaired", "task", "outcomes".
std::string_view eventKindName(OnlineEvent::Kind kind);

/// @brief Reads an event; throws std::invalid_argument naming the field that is missing or wrong.
OnlineEvent eventFromJson(const nlohmann::json& j);
/// @brief The event as JSON (eventFromJson reads it back).
nlohmann::json eventToJson(const OnlineEvent& e);
/// @brief A short description: "leave r3", "sensor_failed r2 camera", "outcomes (12)".
std::string describe(const OnlineEvent& e);

}  // namespace sbcorla
