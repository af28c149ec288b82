// Reading simulation scenarios (docs/online_simulation.md): every bad field is an
// InputError naming the scenario file and the line.

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sbcorla/generators/application.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/problem_reader.hpp"
#include "sbcorla/io/yaml_fields.hpp"
#include "sbcorla/online/scenario.hpp"

namespace sbcorla {
namespace {

using detail::YamlFields;

/// An event's YAML map as the JSON the online events are read from: `min_success` and
/// `plan` are numbers, `ok` a boolean, a numeric `node` an index, the rest text.
nlohmann::json toJson(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  if (node.IsMap()) {
    f.checkOpenMap(node, "event field '" + key + "'");
    nlohmann::json j = nlohmann::json::object();
    for (auto it = node.begin(); it != node.end(); ++it)
      j[it->first.Scalar()] = toJson(f, it->second, it->first.Scalar());
    return j;
  }
  if (node.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& x : node) j.push_back(toJson(f, x, key));
    return j;
  }
  if (!node.IsScalar()) f.fail(node, "event field '" + key + "' has no value");
  const std::string& s = node.Scalar();
  if (key == "min_success") return f.number(node, "event field 'min_success'");
  if (key == "plan") {
    const long long v = f.integer(node, "event field 'plan'");
    if (v < 0) f.fail(node, "event field 'plan' must be >= 0");
    return static_cast<std::uint64_t>(v);
  }
  if (key == "ok") {
    if (s == "true") return true;
    if (s == "false") return false;
    f.fail(node, "event field 'ok' must be true or false, got '" + s + "'");
  }
  if (key == "node" && !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return static_cast<std::uint64_t>(std::stoull(s));
  return s;
}

}  // namespace

double Scenario::trueSuccess(const Schema& schema, std::string_view robot, std::string_view type) const {
  int best = -1;
  double p = schema.success;
  for (const auto& t : truth) {
    if (t.schema != schema.name) continue;
    int rank = 0;
    if (!t.robot.empty()) {
      if (t.robot != robot) continue;
      rank = 2;
    } else if (!t.type.empty()) {
      if (t.type != type) continue;
      rank = 1;
    }
    if (rank > best) best = rank, p = t.success;  // the first of equally specific entries
  }
  return p;
}

Scenario parseScenarioText(const std::string& text, const std::string& source, const std::filesystem::path& base,
                           const ScenarioFileCheck& check) {
  const YamlFields f(source);
  const YAML::Node root = f.load(text);
  f.checkMap(root, "scenario",
             {"name", "team", "task", "generate", "min_success", "episodes", "seed", "improve_seconds",
              "repair_seconds", "prior_strength", "forgetting", "optimism", "truth", "events"});
  Scenario sc;
  sc.name = std::filesystem::path(source).stem().string();
  if (sc.name.empty()) sc.name = "scenario";
  if (const auto n = YamlFields::get(root, "name"); YamlFields::present(n)) sc.name = f.name(n, "name");

  const auto team = YamlFields::get(root, "team");
  const auto task = YamlFields::get(root, "task");
  const auto gen = YamlFields::get(root, "generate");
  if (YamlFields::present(gen)) {
    if (YamlFields::present(team) || YamlFields::present(task))
      f.fail(gen, "give either 'generate' or 'team' (and 'task'), not both");
    f.checkMap(gen, "generate", {"app", "robots", "seed"});
    const auto appNode = YamlFields::get(gen, "app");
    if (!YamlFields::present(appNode)) f.fail(gen, "generate: missing 'app' (A, B, C or D)");
    const auto app = parseApplication(f.scalar(appNode, "generate: app"));
    if (!app) f.fail(appNode, "generate: app must be A, B, C or D, got '" + appNode.Scalar() + "'");
    const auto robotsNode = YamlFields::get(gen, "robots");
    if (!YamlFields::present(robotsNode)) f.fail(gen, "generate: missing 'robots'");
    const long long robots = f.integer(robotsNode, "generate: robots");
    if (robots < 1 || robots > 100000) f.fail(robotsNode, "generate: robots must be in [1, 100000]");
    long long seed = 1;
    if (const auto s = YamlFields::get(gen, "seed"); YamlFields::present(s)) seed = f.integer(s, "generate: seed");
    if (seed < 0) f.fail(YamlFields::get(gen, "seed"), "generate: seed must be >= 0");
    try {
      sc.problem = generateApplication(*app, static_cast<int>(robots), static_cast<std::uint64_t>(seed));
    } catch (const std::invalid_argument& e) {
      f.fail(robotsNode, std::string("generate: ") + e.what());
    }
  } else {
    if (!YamlFields::present(team)) f.fail(root, "missing 'team' (a team file) or 'generate' ({app, robots, seed})");
    const auto teamPath = base / f.scalar(team, "team");
    std::optional<std::filesystem::path> taskPath;
    if (YamlFields::present(task)) taskPath = base / f.scalar(task, "task");
    if (check) {
      check("team", teamPath);
      if (taskPath) check("task", *taskPath);
    }
    sc.problem = readProblem(teamPath, taskPath);
  }

  if (const auto m = YamlFields::get(root, "min_success"); YamlFields::present(m)) {
    const double v = f.number(m, "min_success");
    if (v < 0 || v > 1) f.fail(m, "min_success must be in [0, 1]");
    sc.problem.task.minSuccess = v;
  }
  if (const auto e = YamlFields::get(root, "episodes"); YamlFields::present(e)) {
    const long long v = f.integer(e, "episodes");
    if (v < 1 || v > 1000000) f.fail(e, "episodes must be in [1, 1000000]");
    sc.episodes = static_cast<int>(v);
  }
  if (const auto s = YamlFields::get(root, "seed"); YamlFields::present(s)) {
    const long long v = f.integer(s, "seed");
    if (v < 0) f.fail(s, "seed must be >= 0");
    sc.seed = static_cast<std::uint64_t>(v);
  }
  if (const auto s = YamlFields::get(root, "improve_seconds"); YamlFields::present(s)) {
    const double v = f.number(s, "improve_seconds");
    if (v < 0 || v > 3600) f.fail(s, "improve_seconds must be in [0, 3600]");
    sc.improveSeconds = v;
  }

  if (const auto s = YamlFields::get(root, "repair_seconds"); YamlFields::present(s)) {
    const double v = f.number(s, "repair_seconds");
    if (v <= 0 || v > 3600) f.fail(s, "repair_seconds must be in (0, 3600]");
    sc.repairSeconds = v;
  }
  if (const auto s = YamlFields::get(root, "prior_strength"); YamlFields::present(s)) {
    const double v = f.number(s, "prior_strength");
    if (v <= 0 || v > 1e6) f.fail(s, "prior_strength must be in (0, 1000000]");
    sc.accommodation.priorStrength = v;
  }
  if (const auto s = YamlFields::get(root, "forgetting"); YamlFields::present(s)) {
    const double v = f.number(s, "forgetting");
    if (!(v > 0 && v <= 1)) f.fail(s, fmt::format("forgetting must be in (0,1], got {}", v));
    sc.accommodation.forgetting = v;
  }
  if (const auto s = YamlFields::get(root, "optimism"); YamlFields::present(s)) {
    const double v = f.number(s, "optimism");
    if (!(v >= 0 && v <= 100)) f.fail(s, fmt::format("optimism must be in [0, 100], got {}", v));
    sc.accommodation.optimism = v;
  }

  const Team& t = sc.problem.team;
  std::vector<std::pair<YAML::Node, YAML::Node>> truthAt;  // (type node, robot node) per entry
  for (const auto& entry : f.sequence(YamlFields::get(root, "truth"), "truth")) {
    f.checkMap(entry, "truth entry", {"schema", "type", "robot", "success"});
    TrueSuccess ts;
    const auto schema = YamlFields::get(entry, "schema");
    if (!YamlFields::present(schema)) f.fail(entry, "truth entry: missing 'schema'");
    ts.schema = f.name(schema, "truth entry: schema");
    if (!t.findSchema(ts.schema)) f.fail(schema, "truth entry: unknown schema '" + ts.schema + "'");
    const auto type = YamlFields::get(entry, "type");
    const auto robot = YamlFields::get(entry, "robot");
    if (YamlFields::present(type) && YamlFields::present(robot))
      f.fail(robot, "truth entry: give 'type' or 'robot', not both");
    if (YamlFields::present(type)) ts.type = f.scalar(type, "truth entry: type");
    if (YamlFields::present(robot)) ts.robot = f.name(robot, "truth entry: robot");
    const auto success = YamlFields::get(entry, "success");
    if (!YamlFields::present(success)) f.fail(entry, "truth entry: missing 'success'");
    ts.success = f.number(success, "truth entry: success");
    if (ts.success < 0 || ts.success > 1) f.fail(success, "truth entry: success must be in [0, 1]");
    sc.truth.push_back(std::move(ts));
    truthAt.emplace_back(type, robot);
  }

  for (const auto& entry : f.sequence(YamlFields::get(root, "events"), "events")) {
    f.checkOpenMap(entry, "event");
    const auto ep = YamlFields::get(entry, "episode");
    if (!YamlFields::present(ep)) f.fail(entry, "event: missing 'episode' (after which episode it happens)");
    const long long episode = f.integer(ep, "event: episode");
    if (episode < 1 || episode > sc.episodes)
      f.fail(ep, "event: episode must be in [1, " + std::to_string(sc.episodes) + "] (the episodes)");
    nlohmann::json j = nlohmann::json::object();
    for (auto it = entry.begin(); it != entry.end(); ++it)
      if (it->first.Scalar() != "episode") j[it->first.Scalar()] = toJson(f, it->second, it->first.Scalar());
    ScheduledEvent se;
    se.episode = static_cast<int>(episode);
    try {
      se.event = eventFromJson(j);
    } catch (const std::invalid_argument& e) {
      f.fail(entry, e.what());
    }
    sc.events.push_back(std::move(se));
  }
  // A type or robot of a truth entry must be one of the team's or of a robot that joins.
  std::set<std::string> types, robots;
  for (const Robot& r : t.robots()) {
    std::vector<std::string> names;
    for (SensorId id : r.sensors) names.push_back(t.sensor(id).name);
    types.insert(r.typeLabel.empty() ? canonicalRobotType(names) : r.typeLabel);
    robots.insert(r.id);
  }
  for (const auto& e : sc.events)
    if (e.event.kind == OnlineEvent::Kind::Join) {
      types.insert(e.event.robot.typeLabel.empty() ? canonicalRobotType(e.event.robot.sensors)
                                                   : e.event.robot.typeLabel);
      robots.insert(e.event.robot.id);
    }
  for (std::size_t i = 0; i < sc.truth.size(); ++i) {
    if (!sc.truth[i].type.empty() && !types.contains(sc.truth[i].type))
      f.fail(truthAt[i].first, "truth entry: no robot of type '" + sc.truth[i].type + "' in the team or joining it");
    if (!sc.truth[i].robot.empty() && !robots.contains(sc.truth[i].robot))
      f.fail(truthAt[i].second, "truth entry: no robot '" + sc.truth[i].robot + "' in the team or joining it");
  }
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const ScheduledEvent& a, const ScheduledEvent& b) { return a.episode < b.episode; });
  return sc;
}

Scenario readScenario(const std::filesystem::path& path, const ScenarioFileCheck& check) {
  return parseScenarioText(readInputText(path), path.string(), path.parent_path(), check);
}

}  // namespace sbcorla
