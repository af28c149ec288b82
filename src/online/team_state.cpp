#include "sbcorla/online/team_state.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace sbcorla {

TeamState::TeamState(const Problem& initial) : task_(initial.task) {
  const Team& t = initial.team;
  catalog_.setName(t.name());
  catalog_.setLimits(t.limits());
  for (const Sensor& s : t.sensors()) catalog_.addSensor(s);
  for (const InfoType& i : t.infoTypes()) catalog_.addInfoType(i);
  for (const Schema& s : t.schemas()) catalog_.addSchema(s);
  for (const Robot& r : t.robots()) {
    OnlineRobot o{r.id, {}, r.typeLabel, {}};
    for (SensorId s : r.sensors) o.sensors.push_back(t.sensor(s).name);
    robots_.push_back(std::move(o));
  }
}

const OnlineRobot* TeamState::findRobot(const std::string& id) const {
  const auto it = std::find_if(robots_.begin(), robots_.end(), [&](const OnlineRobot& r) { return r.id == id; });
  return it == robots_.end() ? nullptr : &*it;
}

OnlineRobot& TeamState::robot(const std::string& id) {
  const auto it = std::find_if(robots_.begin(), robots_.end(), [&](const OnlineRobot& r) { return r.id == id; });
  if (it == robots_.end()) throw std::invalid_argument("no robot '" + id + "' in the team");
  return *it;
}

SensorId TeamState::sensorId(const std::string& name) const {
  const auto id = catalog_.findSensor(name);
  if (!id) throw std::invalid_argument("unknown sensor '" + name + "'");
  return *id;
}

void TeamState::addRobot(OnlineRobot robot) {
  if (findRobot(robot.id)) throw std::invalid_argument("robot '" + robot.id + "' is already in the team");
  for (const auto& s : robot.sensors) sensorId(s);
  auto next = robots_;
  next.push_back(std::move(robot));
  build(next, task_);  // throws for a name or type that does not fit, before anything changes
  robots_ = std::move(next);
}

void TeamState::removeRobot(const std::string& id) {
  robot(id);
  std::erase_if(robots_, [&](const OnlineRobot& r) { return r.id == id; });
}

OnlineRobot& TeamState::robotWith(const std::string& id, const std::string& sensor) {
  OnlineRobot& r = robot(id);
  sensorId(sensor);
  if (std::find(r.sensors.begin(), r.sensors.end(), sensor) == r.sensors.end())
    throw std::invalid_argument("robot '" + id + "' has no sensor '" + sensor + "'");
  return r;
}

void TeamState::failSensor(const std::string& id, const std::string& sensor) {
  robotWith(id, sensor).failed.insert(sensor);
}

void TeamState::repairSensor(const std::string& id, const std::string& sensor) {
  robotWith(id, sensor).failed.erase(sensor);
}

void TeamState::setTask(const std::vector<std::string>& required, std::optional<double> minSuccess) {
  Task task = task_;
  task.required.clear();
  for (const auto& name : required) {
    const auto id = catalog_.findInfoType(name);
    if (!id) throw std::invalid_argument("task: unknown information type '" + name + "'");
    task.required.push_back(*id);
  }
  if (minSuccess) task.minSuccess = *minSuccess;
  checkTask(catalog_, task);
  task_ = std::move(task);
}

Problem TeamState::build(const std::vector<OnlineRobot>& robots, const Task& task) const {
  Problem p;
  p.team.setName(catalog_.name());
  p.team.setLimits(catalog_.limits());
  for (const Sensor& s : catalog_.sensors()) p.team.addSensor(s);
  for (const InfoType& i : catalog_.infoTypes()) p.team.addInfoType(i);
  for (const Schema& s : catalog_.schemas()) p.team.addSchema(s);
  for (const OnlineRobot& o : robots) {
    Robot r;
    r.id = o.id;
    for (const auto& s : o.sensors)
      if (!o.failed.contains(s)) r.sensors.push_back(sensorId(s));
    std::sort(r.sensors.begin(), r.sensors.end());
    r.typeLabel = o.typeLabel;
    if (!o.failed.empty() && !o.typeLabel.empty()) {
      // Robots of one type have the same schemas: a degraded robot is a type of its own
      // (unlabelled robots get the canonical type of the sensors that work).
      std::string label = o.typeLabel;
      for (const auto& s : o.failed) label += "-without-" + s;
      r.typeLabel = label;
    }
    p.team.addRobot(std::move(r));
  }
  p.task = task;
  checkTask(p.team, p.task);
  return p;
}

Problem TeamState::problem() const { return build(robots_, task_); }

}  // namespace sbcorla
