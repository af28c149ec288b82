#include "sbcorla/io/problem_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "sbcorla/io/yaml_fields.hpp"

namespace sbcorla {

namespace {

using detail::YamlFields;

std::string listed(const std::vector<std::string>& names) {
  std::string out = "[";
  for (const auto& n : names) out += (out.size() > 1 ? ", " : "") + n;
  return out + "]";
}

class TeamParser {
 public:
  explicit TeamParser(const YamlFields& y) : y_(y) {}

  Team parse(const YAML::Node& root) {
    y_.checkMap(root, "team", {"name", "sensors", "info_types", "schemas", "robots", "limits"});
    if (auto n = YamlFields::get(root, "name"); YamlFields::present(n)) team_.setName(y_.scalar(n, "team name"));
    parseSensors(YamlFields::get(root, "sensors"));
    const auto types = YamlFields::get(root, "info_types");
    if (!YamlFields::present(types)) y_.fail(root, "team: missing 'info_types'");
    parseTypes(types);
    const auto schemas = YamlFields::get(root, "schemas");
    if (!schemas.IsDefined()) y_.fail(root, "team: missing 'schemas'");
    for (const auto& s : y_.sequence(schemas, "schemas")) parseSchema(s);
    const auto robots = YamlFields::get(root, "robots");
    if (!YamlFields::present(robots)) y_.fail(root, "team: missing 'robots' (a team needs at least one robot)");
    const auto list = y_.sequence(robots, "robots");
    if (list.empty()) y_.fail(robots, "team: 'robots' is empty (a team needs at least one robot)");
    for (const auto& r : list) parseRobot(r);
    if (auto l = YamlFields::get(root, "limits"); YamlFields::present(l)) parseLimits(l);
    return std::move(team_);
  }

 private:
  void parseSensors(const YAML::Node& node) {
    if (!YamlFields::present(node)) return;
    y_.checkOpenMap(node, "sensors");
    for (auto it = node.begin(); it != node.end(); ++it) {
      Sensor s{y_.name(it->first, "sensor name"), 0.0};
      const YAML::Node v = it->second;  // a copy: yaml-cpp iterators hand out temporaries
      if (YamlFields::present(v)) {
        y_.checkMap(v, "sensor '" + s.name + "'", {"cost"});
        if (auto c = YamlFields::get(v, "cost"); YamlFields::present(c)) {
          s.cost = y_.number(c, "sensor '" + s.name + "' cost");
          if (s.cost < 0) y_.fail(c, "sensor '" + s.name + "': cost must be >= 0, got " + c.Scalar());
        }
      }
      team_.addSensor(std::move(s));
    }
  }

  void parseTypes(const YAML::Node& node) {
    y_.checkOpenMap(node, "info_types");
    for (auto it = node.begin(); it != node.end(); ++it) {
      InfoType t{y_.name(it->first, "information type name"), Subject::Self, {}};
      const YAML::Node v = it->second;  // a copy: yaml-cpp iterators hand out temporaries
      if (v.IsScalar()) {
        t.doc = v.Scalar();
      } else if (YamlFields::present(v)) {
        y_.checkMap(v, "information type '" + t.name + "'", {"about", "doc"});
        if (auto a = YamlFields::get(v, "about"); YamlFields::present(a)) {
          const std::string about = y_.scalar(a, "about");
          if (about == "other")
            t.about = Subject::Other;
          else if (about != "self")
            y_.fail(a, "information type '" + t.name + "': about must be 'self' or 'other', got '" + about + "'");
        }
        if (auto d = YamlFields::get(v, "doc"); YamlFields::present(d)) t.doc = y_.scalar(d, "doc");
      }
      team_.addInfoType(std::move(t));
    }
  }

  TypeId typeRef(const YAML::Node& node, const std::string& owner, std::string_view what) {
    const std::string name = y_.name(node, owner + " " + std::string(what));
    auto id = team_.findInfoType(name);
    if (!id) y_.fail(node, owner + ": " + std::string(what) + " '" + name + "' is not a declared information type");
    return *id;
  }

  std::vector<SensorId> sensorRefs(const YAML::Node& node, const std::string& owner) {
    std::vector<SensorId> out;
    for (const auto& s : y_.sequence(node, owner + " sensors")) {
      const std::string name = y_.name(s, owner + " sensor");
      auto id = team_.findSensor(name);
      if (!id) y_.fail(s, owner + ": sensor '" + name + "' is not declared under 'sensors'");
      if (std::find(out.begin(), out.end(), *id) != out.end())
        y_.fail(s, owner + ": sensor '" + name + "' is listed twice");
      out.push_back(*id);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  void parseSchema(const YAML::Node& node) {
    y_.checkMap(node, "schema", {"name", "kind", "sensors", "inputs", "output", "send", "receive", "cost", "success"});
    const auto nameNode = YamlFields::get(node, "name");
    if (!nameNode.IsDefined()) y_.fail(node, "schema: missing 'name'");
    Schema s;
    s.name = y_.name(nameNode, "schema name");
    if (team_.findSchema(s.name)) y_.fail(nameNode, "schema '" + s.name + "' is declared twice");
    const std::string owner = "schema '" + s.name + "'";
    const auto kindNode = YamlFields::get(node, "kind");
    if (!kindNode.IsDefined()) y_.fail(node, owner + ": missing 'kind'");
    const std::string kind = y_.scalar(kindNode, owner + " kind");
    static const std::pair<const char*, SchemaKind> kinds[] = {{"perceptual", SchemaKind::Perceptual},
                                                               {"motor", SchemaKind::Motor},
                                                               {"communication", SchemaKind::Communication},
                                                               {"valuation", SchemaKind::Valuation},
                                                               {"learning", SchemaKind::Learning}};
    auto k = std::find_if(std::begin(kinds), std::end(kinds), [&](const auto& p) { return kind == p.first; });
    if (k == std::end(kinds))
      y_.fail(kindNode, owner + ": kind must be one of perceptual, motor, communication, valuation, learning; got '" +
                            kind + "'");
    s.kind = k->second;
    s.sensors = sensorRefs(YamlFields::get(node, "sensors"), owner);
    const auto inputs = YamlFields::get(node, "inputs");
    const auto output = YamlFields::get(node, "output");
    const auto send = YamlFields::get(node, "send");
    const auto receive = YamlFields::get(node, "receive");
    if (s.isCommunication()) {
      if (inputs.IsDefined()) y_.fail(inputs, owner + ": a communication schema has send/receive, not 'inputs'");
      if (output.IsDefined()) y_.fail(output, owner + ": a communication schema has send/receive, not 'output'");
      if (!send.IsDefined()) y_.fail(node, owner + ": a communication schema needs 'send'");
      if (!receive.IsDefined()) y_.fail(node, owner + ": a communication schema needs 'receive'");
      s.send = typeRef(send, owner, "send type");
      s.receive = typeRef(receive, owner, "receive type");
    } else {
      if (send.IsDefined()) y_.fail(send, owner + ": only communication schemas have 'send'");
      if (receive.IsDefined()) y_.fail(receive, owner + ": only communication schemas have 'receive'");
      if (!output.IsDefined()) y_.fail(node, owner + ": missing 'output'");
      s.output = typeRef(output, owner, "output");
      for (const auto& in : y_.sequence(inputs, owner + " inputs")) {
        const TypeId t = typeRef(in, owner, "input");
        if (std::find(s.inputs.begin(), s.inputs.end(), t) != s.inputs.end())
          y_.fail(in, owner + ": input '" + in.Scalar() + "' is listed twice");
        s.inputs.push_back(t);
      }
    }
    const auto cost = YamlFields::get(node, "cost");
    if (!YamlFields::present(cost)) y_.fail(node, owner + ": missing 'cost'");
    s.cost = y_.number(cost, owner + " cost");
    if (s.cost < 0) y_.fail(cost, owner + ": cost must be >= 0, got " + cost.Scalar());
    if (auto p = YamlFields::get(node, "success"); YamlFields::present(p)) {
      s.success = y_.number(p, owner + " success");
      if (!(s.success > 0 && s.success <= 1)) y_.fail(p, owner + ": success must be in (0, 1], got " + p.Scalar());
    }
    team_.addSchema(std::move(s));
  }

  void parseRobot(const YAML::Node& node) {
    y_.checkMap(node, "robot", {"id", "sensors", "type"});
    const auto idNode = YamlFields::get(node, "id");
    if (!idNode.IsDefined()) y_.fail(node, "robot: missing 'id'");
    Robot r;
    r.id = y_.name(idNode, "robot id");
    if (team_.findRobot(r.id)) y_.fail(idNode, "robot '" + r.id + "' is declared twice");
    const std::string owner = "robot '" + r.id + "'";
    r.sensors = sensorRefs(YamlFields::get(node, "sensors"), owner);
    const auto typeNode = YamlFields::get(node, "type");
    if (typeNode.IsDefined()) r.typeLabel = y_.name(typeNode, owner + " type");
    std::vector<std::string> names;
    for (SensorId s : r.sensors) names.push_back(team_.sensor(s).name);
    const std::string type = r.typeLabel.empty() ? canonicalRobotType(names) : r.typeLabel;
    auto [it, inserted] = typeOwner_.emplace(type, TypeOwner{r.id, r.sensors, node.Mark().line + 1});
    if (!inserted && it->second.sensors != r.sensors) {
      std::vector<std::string> theirs;
      for (SensorId s : it->second.sensors) theirs.push_back(team_.sensor(s).name);
      y_.fail(typeNode.IsDefined() ? typeNode : node,
              owner + ": type '" + type + "' with sensors " + listed(names) + ", but robot '" + it->second.robot +
                  "' (line " + std::to_string(it->second.line) + ") of that type has sensors " + listed(theirs));
    }
    team_.addRobot(std::move(r));
  }

  void parseLimits(const YAML::Node& node) {
    y_.checkMap(node, "limits", {"max_subteam", "max_help"});
    TeamLimits limits;
    auto read = [&](const char* key, int& into) {
      const auto v = YamlFields::get(node, key);
      if (!YamlFields::present(v)) return;
      const long long x = y_.integer(v, std::string("limits ") + key);
      if (x < 1 || x > 1'000'000)
        y_.fail(v, std::string("limits: ") + key + " must be an integer >= 1, got " + v.Scalar());
      into = static_cast<int>(x);
    };
    read("max_subteam", limits.maxSubteam);
    read("max_help", limits.maxHelp);
    team_.setLimits(limits);
  }

  struct TypeOwner {
    std::string robot;
    std::vector<SensorId> sensors;
    int line;
  };
  const YamlFields& y_;
  Team team_;
  std::unordered_map<std::string, TypeOwner> typeOwner_;
};

Task parseTaskNode(const YamlFields& y, const YAML::Node& root, const Team& team) {
  y.checkMap(root, "task", {"name", "requires", "min_success"});
  Task task;
  if (auto n = YamlFields::get(root, "name"); YamlFields::present(n)) task.name = y.scalar(n, "task name");
  const auto req = YamlFields::get(root, "requires");
  if (!req.IsDefined()) y.fail(root, "task: missing 'requires'");
  const auto list = y.sequence(req, "task requires");
  if (list.empty()) y.fail(req, "task: 'requires' must name at least one information type");
  for (const auto& t : list) {
    const std::string name = y.name(t, "required type");
    auto id = team.findInfoType(name);
    if (!id) y.fail(t, "task: required type '" + name + "' is not a declared information type of the team");
    if (std::find(task.required.begin(), task.required.end(), *id) != task.required.end())
      y.fail(t, "task: required type '" + name + "' is listed twice");
    task.required.push_back(*id);
  }
  if (auto n = YamlFields::get(root, "min_success"); YamlFields::present(n)) {
    const double v = y.number(n, "task min_success");
    if (!(v >= 0.0 && v <= 1.0)) y.fail(n, "task: min_success must be in [0, 1], got " + y.scalar(n, "min_success"));
    task.minSuccess = v;
  }
  return task;
}

}  // namespace

ParsedTeamFile parseTeamText(const std::string& text, const std::string& source) {
  YamlFields y(source);
  const YAML::Node root = y.load(text);
  if (!root.IsMap()) y.fail(root, "a team file must be a map (keys sensors, info_types, schemas, robots, ...)");
  ParsedTeamFile out;
  if (YamlFields::get(root, "team").IsDefined() || YamlFields::get(root, "task").IsDefined()) {
    y.checkMap(root, "combined file", {"team", "task"});
    const auto teamNode = YamlFields::get(root, "team");
    if (!teamNode.IsDefined()) y.fail(root, "combined file: missing 'team'");
    out.team = TeamParser(y).parse(teamNode);
    if (auto taskNode = YamlFields::get(root, "task"); taskNode.IsDefined())
      out.task = parseTaskNode(y, taskNode, out.team);
  } else {
    out.team = TeamParser(y).parse(root);
  }
  return out;
}

Task parseTaskText(const std::string& text, const std::string& source, const Team& team) {
  YamlFields y(source);
  return parseTaskNode(y, y.load(text), team);
}

ParsedTeamFile readTeamFile(const std::filesystem::path& path) {
  return parseTeamText(readInputText(path), path.string());
}

Task readTaskFile(const std::filesystem::path& path, const Team& team) {
  return parseTaskText(readInputText(path), path.string(), team);
}

namespace {

/// The problem of a parsed team file and, when given, a separate task (read by `readTask`
/// only then, after the team).
template <class ReadTask>
Problem combine(ParsedTeamFile parsed, const std::string& teamSource, bool haveTask, ReadTask readTask) {
  Problem problem{std::move(parsed.team), {}};
  if (haveTask) {
    if (parsed.task)
      throw InputError(teamSource, 0, 0,
                       "this file already holds a task; give either it alone or a team file with a separate task file");
    problem.task = readTask(problem.team);
  } else if (parsed.task) {
    problem.task = std::move(*parsed.task);
  } else {
    throw InputError(teamSource, 0, 0, "no task: give a task file, or a file holding both team: and task:");
  }
  return problem;
}

}  // namespace

Problem readProblem(const std::filesystem::path& teamPath, const std::optional<std::filesystem::path>& taskPath) {
  return combine(readTeamFile(teamPath), teamPath.string(), taskPath.has_value(),
                 [&](const Team& team) { return readTaskFile(*taskPath, team); });
}

Problem parseProblemText(const std::string& teamText, const std::string& teamSource,
                         const std::optional<std::string>& taskText, const std::string& taskSource) {
  return combine(parseTeamText(teamText, teamSource), teamSource, taskText.has_value(),
                 [&](const Team& team) { return parseTaskText(*taskText, taskSource, team); });
}

}  // namespace sbcorla
