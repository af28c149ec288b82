#include "sbcorla/server/problem_store.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/problem_writer.hpp"
#include "sbcorla/model/schema.hpp"

namespace sbcorla::server {

nlohmann::json problemSummary(const HeldProblem& held, bool withTexts) {
  const Team& team = held.problem->team;
  nlohmann::json robots = nlohmann::json::array();
  for (const Robot& r : team.robots()) {
    nlohmann::json sensors = nlohmann::json::array();
    for (const SensorId s : r.sensors) sensors.push_back(team.sensor(s).name);
    robots.push_back({{"id", r.id}, {"type", r.type}, {"sensors", std::move(sensors)}});
  }
  nlohmann::json schemas = nlohmann::json::array();
  for (const Schema& s : team.schemas()) schemas.push_back({{"name", s.name}, {"kind", std::string(kindName(s.kind))}});
  nlohmann::json required = nlohmann::json::array();
  for (const TypeId t : held.problem->task.required) required.push_back(team.infoType(t).name);
  nlohmann::json j = {{"id", held.id},
                      {"source", held.source},
                      {"robots", std::move(robots)},
                      {"sensors", team.sensors().size()},
                      {"schemas", std::move(schemas)},
                      {"requires", std::move(required)}};
  if (withTexts) {
    j["team_yaml"] = teamToYaml(team);
    j["task_yaml"] = taskToYaml(team, held.problem->task);
  }
  return j;
}

ProblemStore::ProblemStore(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

HeldProblem ProblemStore::add(const std::string& teamText, const std::optional<std::string>& taskText,
                              const std::string& teamSource, const std::string& taskSource) {
  return hold(parseProblemText(teamText, teamSource, taskText, taskSource), "upload");
}

HeldProblem ProblemStore::generate(const std::string& application, int robots, std::uint64_t seed) {
  const auto app = parseApplication(application);
  if (!app) throw std::invalid_argument(fmt::format("application must be one of A, B, C, D, got '{}'", application));
  return hold(generateApplication(*app, robots, seed),
              fmt::format("generate {}-{} seed {}", applicationInfo(*app).letter, robots, seed));
}

HeldProblem ProblemStore::hold(Problem problem, std::string source) {
  const std::lock_guard lock(mutex_);
  HeldProblem held{fmt::format("p{}", next_++), std::move(source), std::make_shared<const Problem>(std::move(problem))};
  held_.push_front(held);
  if (held_.size() > capacity_) held_.pop_back();
  return held;
}

std::optional<HeldProblem> ProblemStore::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = std::find_if(held_.begin(), held_.end(), [&](const HeldProblem& h) { return h.id == id; });
  if (it == held_.end()) return std::nullopt;
  return *it;
}

std::vector<HeldProblem> ProblemStore::list() const {
  const std::lock_guard lock(mutex_);
  return {held_.begin(), held_.end()};
}

}  // namespace sbcorla::server
