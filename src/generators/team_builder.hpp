#pragma once
// Private helpers shared by the application generators (header-only): declare sensors,
// information types and schemas by name from small tables, and add robots by sensor names.
// Every name a table refers to must have been declared first (a generator bug otherwise).

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sbcorla/model/task.hpp"

namespace sbcorla::detail {

struct SensorRow {
  std::string name;
  double cost;
};

struct TypeRow {
  std::string name;
  Subject about;
  std::string doc;
};

/// One schema. For a communication schema `output` is the `send` type and `receive` the
/// received one; for every other schema `receive` stays empty.
struct SchemaRow {
  std::string name;
  SchemaKind kind;
  std::vector<std::string> sensors;
  std::vector<std::string> inputs;
  std::string output;
  std::string receive;
  double cost;
  double success;
};

inline SensorId sensorNamed(const Team& team, const std::string& name) {
  const auto id = team.findSensor(name);
  if (!id) throw std::logic_error("application generator: undeclared sensor '" + name + "'");
  return *id;
}

inline TypeId typeNamed(const Team& team, const std::string& name) {
  const auto id = team.findInfoType(name);
  if (!id) throw std::logic_error("application generator: undeclared information type '" + name + "'");
  return *id;
}

/// Sensor ids of `names`, sorted and distinct (as Schema and Robot require).
inline std::vector<SensorId> sensorIds(const Team& team, const std::vector<std::string>& names) {
  std::vector<SensorId> ids;
  ids.reserve(names.size());
  for (const auto& n : names) ids.push_back(sensorNamed(team, n));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

inline void addSensors(Team& team, std::span<const SensorRow> rows) {
  for (const auto& r : rows) team.addSensor(Sensor{r.name, r.cost});
}

inline void addTypes(Team& team, std::span<const TypeRow> rows) {
  for (const auto& r : rows) team.addInfoType(InfoType{r.name, r.about, r.doc});
}

inline SchemaId addSchemaRow(Team& team, const SchemaRow& row) {
  Schema s;
  s.name = row.name;
  s.kind = row.kind;
  s.sensors = sensorIds(team, row.sensors);
  if (row.kind == SchemaKind::Communication) {
    s.send = typeNamed(team, row.output);
    s.receive = typeNamed(team, row.receive);
  } else {
    for (const auto& in : row.inputs) s.inputs.push_back(typeNamed(team, in));
    s.output = typeNamed(team, row.output);
  }
  s.cost = row.cost;
  s.success = row.success;
  return team.addSchema(std::move(s));
}

inline void addSchemas(Team& team, std::span<const SchemaRow> rows) {
  for (const auto& r : rows) addSchemaRow(team, r);
}

/// Robot ids are r1..rN.
inline std::string robotName(int index1) { return "r" + std::to_string(index1); }

inline RobotId addRobotWith(Team& team, int index1, const std::vector<std::string>& sensors) {
  Robot robot;
  robot.id = robotName(index1);
  robot.sensors = sensorIds(team, sensors);
  return team.addRobot(std::move(robot));
}

inline Task makeTask(const Team& team, std::string name, const std::vector<std::string>& required) {
  Task task;
  task.name = std::move(name);
  for (const auto& r : required) task.required.push_back(typeNamed(team, r));
  checkTask(team, task);
  return task;
}

/// Throws std::invalid_argument naming the application and its minimum team size.
inline void requireRobots(int robots, int minimum, const std::string& app) {
  if (robots < minimum)
    throw std::invalid_argument("application " + app + " needs at least " + std::to_string(minimum) + " robots, got " +
                                std::to_string(robots));
}

}  // namespace sbcorla::detail
