#pragma once
/// @file team.hpp
/// @brief A robot team configuration: sensors, information types, schemas, robots, limits.

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "sbcorla/model/ids.hpp"
#include "sbcorla/model/info_type.hpp"
#include "sbcorla/model/robot.hpp"
#include "sbcorla/model/schema.hpp"
#include "sbcorla/model/sensor.hpp"

namespace sbcorla {

/// @brief MSS and MTH (spec section 3).
struct TeamLimits {
  int maxSubteam = 3;  ///< MSS: robots that may contribute to one robot's goal, itself included
  int maxHelp = 3;     ///< MTH: distinct robots one robot may send information to
};

/// @brief True for a non-empty name made of letters, digits, '_', '-' and '.'.
bool isValidName(std::string_view name);

/// @brief The canonical robot type of a sensor set: sorted names joined by '+'.
std::string canonicalRobotType(std::vector<std::string> sensorNames);

/// @brief A team configuration. Entities are added in the order sensors, information
/// types, schemas, robots; each `add` checks its invariants and throws
/// std::invalid_argument on misuse (the file readers check the same rules first and
/// report them with file and line).
class Team {
 public:
  void setName(std::string name) { name_ = std::move(name); }
  void setLimits(TeamLimits limits);

  SensorId addSensor(Sensor sensor);
  TypeId addInfoType(InfoType type);
  SchemaId addSchema(Schema schema);
  RobotId addRobot(Robot robot);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const TeamLimits& limits() const { return limits_; }
  [[nodiscard]] std::span<const Sensor> sensors() const { return sensors_; }
  [[nodiscard]] std::span<const InfoType> infoTypes() const { return types_; }
  [[nodiscard]] std::span<const Schema> schemas() const { return schemas_; }
  [[nodiscard]] std::span<const Robot> robots() const { return robots_; }
  [[nodiscard]] const Sensor& sensor(SensorId id) const { return sensors_.at(id); }
  [[nodiscard]] const InfoType& infoType(TypeId id) const { return types_.at(id); }
  [[nodiscard]] const Schema& schema(SchemaId id) const { return schemas_.at(id); }
  [[nodiscard]] const Robot& robot(RobotId id) const { return robots_.at(id); }
  [[nodiscard]] std::size_t robotCount() const { return robots_.size(); }

  [[nodiscard]] std::optional<SensorId> findSensor(std::string_view name) const;
  [[nodiscard]] std::optional<TypeId> findInfoType(std::string_view name) const;
  [[nodiscard]] std::optional<SchemaId> findSchema(std::string_view name) const;
  [[nodiscard]] std::optional<RobotId> findRobot(std::string_view id) const;

  /// @brief Schemas available on a robot (all whose sensors it has), ascending ids.
  [[nodiscard]] std::span<const SchemaId> schemasOf(RobotId robot) const;
  /// @brief Whether `robot` has every sensor `schema` needs.
  [[nodiscard]] bool hasSchema(RobotId robot, SchemaId schema) const;
  /// @brief Distinct robot types, in order of first appearance.
  [[nodiscard]] const std::vector<std::string>& robotTypes() const { return typeNames_; }

  /// @brief Output type of an instance of `schema` in `role` (kNoId for a send node).
  [[nodiscard]] TypeId outputOf(SchemaId schema, Role role) const;
  /// @brief Local inputs of an instance: the schema inputs, `send` for a send node,
  /// none for a receive node (which is fed by a link).
  [[nodiscard]] std::span<const TypeId> inputsOf(SchemaId schema, Role role) const;
  /// @brief Whether an instance in `role` needs a partner (`about`), spec section 3.
  [[nodiscard]] bool isRelational(SchemaId schema, Role role) const;
  [[nodiscard]] bool isOther(TypeId type) const { return types_.at(type).about == Subject::Other; }

 private:
  struct SensorClass {
    std::vector<SensorId> sensors;
    std::vector<SchemaId> schemas;  ///< sorted
  };
  std::uint32_t classFor(const std::vector<SensorId>& sensors);
  void indexSchemas();
  void requireNoRobots(const char* what) const;

  std::string name_;
  TeamLimits limits_;
  std::vector<Sensor> sensors_;
  std::vector<InfoType> types_;
  std::vector<Schema> schemas_;
  std::vector<Robot> robots_;
  std::vector<std::uint32_t> robotClass_;
  std::vector<SensorClass> classes_;
  std::vector<SchemaId> sensorless_;                 ///< schemas every robot has
  std::vector<std::vector<SchemaId>> byRareSensor_;  ///< schemas by their least used sensor
  std::map<std::vector<SensorId>, std::uint32_t> classIndex_;
  std::unordered_map<std::string, SensorId> sensorIndex_;
  std::unordered_map<std::string, TypeId> typeIndex_;
  std::unordered_map<std::string, SchemaId> schemaIndex_;
  std::unordered_map<std::string, RobotId> robotIndex_;
  std::unordered_map<std::string, std::uint32_t> typeClass_;  ///< robot type -> sensor class
  std::vector<std::string> typeNames_;
};

}  // namespace sbcorla
