#include "sbcorla/model/team.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sbcorla/model/task.hpp"

namespace sbcorla {

std::string_view kindName(SchemaKind kind) {
  switch (kind) {
    case SchemaKind::Perceptual: return "perceptual";
    case SchemaKind::Motor: return "motor";
    case SchemaKind::Communication: return "communication";
    case SchemaKind::Valuation: return "valuation";
    case SchemaKind::Learning: return "learning";
  }
  return "?";
}

std::string_view roleName(Role role) {
  switch (role) {
    case Role::None: return "";
    case Role::Send: return "send";
    case Role::Receive: return "receive";
  }
  return "?";
}

bool isValidName(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

std::string canonicalRobotType(std::vector<std::string> sensorNames) {
  std::sort(sensorNames.begin(), sensorNames.end());
  std::string out;
  for (const auto& s : sensorNames) {
    if (!out.empty()) out += '+';
    out += s;
  }
  return out;
}

namespace {

void requireName(std::string_view what, const std::string& name) {
  if (!isValidName(name))
    throw std::invalid_argument(std::string(what) + " name '" + name +
                                "' must be non-empty and made of letters, digits, '_', '-', '.'");
}

template <class Map>
std::uint32_t insertUnique(Map& index, std::string_view what, const std::string& name, std::size_t next) {
  requireName(what, name);
  auto [it, inserted] = index.emplace(name, static_cast<std::uint32_t>(next));
  if (!inserted) throw std::invalid_argument(std::string(what) + " '" + name + "' is declared twice");
  return it->second;
}

template <class Map>
std::optional<std::uint32_t> lookup(const Map& index, std::string_view name) {
  auto it = index.find(std::string(name));
  if (it == index.end()) return std::nullopt;
  return it->second;
}

bool sortedDistinct(const std::vector<std::uint32_t>& v) {
  return std::adjacent_find(v.begin(), v.end(), std::greater_equal<>()) == v.end();
}

}  // namespace

void Team::requireNoRobots(const char* what) const {
  if (!robots_.empty()) throw std::logic_error(std::string("Team: add ") + what + " before robots");
}

void Team::setLimits(TeamLimits limits) {
  if (limits.maxSubteam < 1) throw std::invalid_argument("max_subteam must be >= 1");
  if (limits.maxHelp < 1) throw std::invalid_argument("max_help must be >= 1");
  limits_ = limits;
}

SensorId Team::addSensor(Sensor sensor) {
  requireNoRobots("sensors");
  if (!std::isfinite(sensor.cost) || sensor.cost < 0)
    throw std::invalid_argument("sensor '" + sensor.name + "': cost must be finite and >= 0");
  insertUnique(sensorIndex_, "sensor", sensor.name, sensors_.size());
  sensors_.push_back(std::move(sensor));
  return static_cast<SensorId>(sensors_.size() - 1);
}

TypeId Team::addInfoType(InfoType type) {
  requireNoRobots("information types");
  insertUnique(typeIndex_, "information type", type.name, types_.size());
  types_.push_back(std::move(type));
  return static_cast<TypeId>(types_.size() - 1);
}

SchemaId Team::addSchema(Schema schema) {
  requireNoRobots("schemas");
  const std::string& n = schema.name;
  auto bad = [&](const std::string& why) { return std::invalid_argument("schema '" + n + "': " + why); };
  auto knownType = [&](TypeId t) { return t < types_.size(); };
  for (SensorId s : schema.sensors)
    if (s >= sensors_.size()) throw bad("unknown sensor");
  if (!sortedDistinct(schema.sensors)) throw bad("sensors must be sorted and distinct");
  if (schema.isCommunication()) {
    if (!knownType(schema.send) || !knownType(schema.receive)) throw bad("needs send and receive");
    if (!schema.inputs.empty() || schema.output != kNoId) throw bad("a communication schema has no inputs/output");
  } else {
    if (!knownType(schema.output)) throw bad("needs an output");
    if (schema.send != kNoId || schema.receive != kNoId) throw bad("only communication schemas have send/receive");
    for (TypeId t : schema.inputs)
      if (!knownType(t)) throw bad("unknown input type");
    auto sorted = schema.inputs;
    std::sort(sorted.begin(), sorted.end());
    if (!sortedDistinct(sorted)) throw bad("inputs must be distinct");
  }
  if (!std::isfinite(schema.cost) || schema.cost < 0) throw bad("cost must be finite and >= 0");
  if (!(schema.success > 0.0 && schema.success <= 1.0)) throw bad("success must be in (0, 1]");
  insertUnique(schemaIndex_, "schema", schema.name, schemas_.size());
  schemas_.push_back(std::move(schema));
  return static_cast<SchemaId>(schemas_.size() - 1);
}

void Team::indexSchemas() {
  // Each schema is filed under its sensor that the fewest schemas need: per-robot sensors
  // (formation links, say) then lead straight to their few schemas, and a sensor every
  // robot has (comm) only to the schemas that need nothing else.
  std::vector<std::size_t> uses(sensors_.size(), 0);
  for (const Schema& sc : schemas_)
    for (SensorId s : sc.sensors) ++uses[s];
  byRareSensor_.assign(sensors_.size(), {});
  for (SchemaId id = 0; id < schemas_.size(); ++id) {
    const auto& need = schemas_[id].sensors;
    if (need.empty()) {
      sensorless_.push_back(id);
      continue;
    }
    SensorId rare = need.front();
    for (SensorId s : need)
      if (uses[s] < uses[rare]) rare = s;
    byRareSensor_[rare].push_back(id);
  }
}

std::uint32_t Team::classFor(const std::vector<SensorId>& sensors) {
  if (auto it = classIndex_.find(sensors); it != classIndex_.end()) return it->second;
  if (robots_.empty() && classes_.empty()) indexSchemas();
  // Only schemas filed under one of the class's sensors can apply, so the work per class
  // follows what it may have, not the whole schema list.
  SensorClass cls;
  cls.sensors = sensors;
  cls.schemas = sensorless_;
  for (SensorId s : sensors)
    for (SchemaId sc : byRareSensor_[s]) {
      const auto& need = schemas_[sc].sensors;
      if (std::includes(sensors.begin(), sensors.end(), need.begin(), need.end())) cls.schemas.push_back(sc);
    }
  std::sort(cls.schemas.begin(), cls.schemas.end());
  classes_.push_back(std::move(cls));
  const auto id = static_cast<std::uint32_t>(classes_.size() - 1);
  classIndex_.emplace(sensors, id);
  return id;
}

RobotId Team::addRobot(Robot robot) {
  for (SensorId s : robot.sensors)
    if (s >= sensors_.size()) throw std::invalid_argument("robot '" + robot.id + "': unknown sensor");
  if (!sortedDistinct(robot.sensors))
    throw std::invalid_argument("robot '" + robot.id + "': sensors must be sorted and distinct");
  if (!robot.typeLabel.empty()) {
    requireName("robot type", robot.typeLabel);
    robot.type = robot.typeLabel;
  } else {
    std::vector<std::string> names;
    names.reserve(robot.sensors.size());
    for (SensorId s : robot.sensors) names.push_back(sensors_[s].name);
    robot.type = canonicalRobotType(std::move(names));
  }
  std::uint32_t cls = kNoId;
  if (auto it = typeClass_.find(robot.type); it != typeClass_.end()) {
    if (classes_[it->second].sensors != robot.sensors)
      throw std::invalid_argument("robot '" + robot.id + "': type '" + robot.type +
                                  "' is used by robots with other sensors");
    cls = it->second;
  }
  const auto id = insertUnique(robotIndex_, "robot", robot.id, robots_.size());
  if (cls == kNoId) {
    cls = classFor(robot.sensors);
    typeClass_.emplace(robot.type, cls);
    typeNames_.push_back(robot.type);
  }
  robotClass_.push_back(cls);
  robots_.push_back(std::move(robot));
  return id;
}

std::optional<SensorId> Team::findSensor(std::string_view name) const { return lookup(sensorIndex_, name); }
std::optional<TypeId> Team::findInfoType(std::string_view name) const { return lookup(typeIndex_, name); }
std::optional<SchemaId> Team::findSchema(std::string_view name) const { return lookup(schemaIndex_, name); }
std::optional<RobotId> Team::findRobot(std::string_view id) const { return lookup(robotIndex_, id); }

std::span<const SchemaId> Team::schemasOf(RobotId robot) const { return classes_[robotClass_.at(robot)].schemas; }

bool Team::hasSchema(RobotId robot, SchemaId schema) const {
  const auto& list = classes_[robotClass_.at(robot)].schemas;
  return std::binary_search(list.begin(), list.end(), schema);
}

TypeId Team::outputOf(SchemaId schema, Role role) const {
  const Schema& s = schemas_.at(schema);
  if (!s.isCommunication()) return s.output;
  return role == Role::Receive ? s.receive : kNoId;
}

std::span<const TypeId> Team::inputsOf(SchemaId schema, Role role) const {
  const Schema& s = schemas_.at(schema);
  if (!s.isCommunication()) return s.inputs;
  if (role == Role::Send) return {&s.send, 1};
  return {};
}

bool Team::isRelational(SchemaId schema, Role role) const {
  const Schema& s = schemas_.at(schema);
  if (s.isCommunication()) {
    if (role == Role::Send) return isOther(s.send);
    if (role == Role::Receive) return isOther(s.receive);
    return false;
  }
  if (isOther(s.output)) return true;
  return std::any_of(s.inputs.begin(), s.inputs.end(), [&](TypeId t) { return isOther(t); });
}

void checkTask(const Team& team, const Task& task) {
  if (task.required.empty()) throw std::invalid_argument("task: requires must not be empty");
  auto sorted = task.required;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("task: a required type is listed twice");
  for (TypeId t : task.required)
    if (t >= team.infoTypes().size()) throw std::invalid_argument("task: unknown required type");
  if (task.minSuccess && !(*task.minSuccess >= 0.0 && *task.minSuccess <= 1.0))
    throw std::invalid_argument("task: min_success must be in [0, 1], got " + std::to_string(*task.minSuccess));
}

Problem withLimits(const Problem& problem, std::optional<int> maxSubteam, std::optional<int> maxHelp) {
  Problem p = problem;
  TeamLimits limits = p.team.limits();
  if (maxSubteam) limits.maxSubteam = *maxSubteam;
  if (maxHelp) limits.maxHelp = *maxHelp;
  p.team.setLimits(limits);
  return p;
}

}  // namespace sbcorla
