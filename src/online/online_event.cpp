#include "sbcorla/online/online_event.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {
namespace {

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("event: " + what); }

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) bad(where + ": missing '" + key + "'");
  return j.at(key);
}

std::string text(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = field(j, key, where);
  if (!v.is_string() || v.get<std::string>().empty()) bad(where + ": '" + key + "' must be a non-empty string");
  return v.get<std::string>();
}

std::vector<std::string> names(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = field(j, key, where);
  if (!v.is_array()) bad(where + ": '" + key + "' must be a list of names");
  std::vector<std::string> out;
  for (const auto& x : v) {
    if (!x.is_string()) bad(where + ": '" + key + "' must be a list of names");
    out.push_back(x.get<std::string>());
  }
  return out;
}

void onlyKeys(const nlohmann::json& j, std::initializer_list<std::string_view> keys, const std::string& where) {
  for (const auto& [k, v] : j.items())
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) bad(where + ": unknown field '" + k + "'");
}

}  // namespace

std::string_view eventKindName(OnlineEvent::Kind kind) {
  switch (kind) {
    case OnlineEvent::Kind::Join: return "join";
    case OnlineEvent::Kind::Leave: return "leave";
    case OnlineEvent::Kind::SensorFailed: return "sensor_failed";
    case OnlineEvent::Kind::SensorRepaired: return "sensor_repaired";
    case OnlineEvent::Kind::Task: return "task";
    case OnlineEvent::Kind::Outcomes: return "outcomes";
  }
  return "?";
}

OnlineEvent eventFromJson(const nlohmann::json& j) {
  if (!j.is_object()) bad("must be a JSON object with an 'event' field");
  const std::string kind = text(j, "event", "event");
  OnlineEvent e;
  const std::string where = "'" + kind + "'";
  if (kind == "join") {
    e.kind = OnlineEvent::Kind::Join;
    onlyKeys(j, {"event", "robot"}, where);
    const auto& r = field(j, "robot", where);
    if (!r.is_object()) bad(where + ": 'robot' must be an object {id, sensors, type}");
    onlyKeys(r, {"id", "sensors", "type"}, where + " robot");
    e.robot.id = text(r, "id", where + " robot");
    e.robot.sensors = names(r, "sensors", where + " robot");
    if (r.contains("type")) e.robot.typeLabel = text(r, "type", where + " robot");
  } else if (kind == "leave") {
    e.kind = OnlineEvent::Kind::Leave;
    onlyKeys(j, {"event", "robot"}, where);
    e.robotId = text(j, "robot", where);
  } else if (kind == "sensor_failed" || kind == "sensor_repaired") {
    e.kind = kind == "sensor_failed" ? OnlineEvent::Kind::SensorFailed : OnlineEvent::Kind::SensorRepaired;
    onlyKeys(j, {"event", "robot", "sensor"}, where);
    e.robotId = text(j, "robot", where);
    e.sensor = text(j, "sensor", where);
  } else if (kind == "task") {
    e.kind = OnlineEvent::Kind::Task;
    onlyKeys(j, {"event", "requires", "min_success"}, where);
    e.required = names(j, "requires", where);
    if (j.contains("min_success")) {
      const auto& m = j.at("min_success");
      if (!m.is_number() || m.get<double>() < 0 || m.get<double>() > 1)
        bad(where + ": 'min_success' must be in [0, 1]");
      e.minSuccess = m.get<double>();
    }
  } else if (kind == "outcomes") {
    e.kind = OnlineEvent::Kind::Outcomes;
    onlyKeys(j, {"event", "plan", "outcomes"}, where);
    if (j.contains("plan")) {
      if (!j.at("plan").is_number_unsigned()) bad(where + ": 'plan' must be a plan version (a number >= 0)");
      e.plan = j.at("plan").get<std::uint64_t>();
    }
    const auto& list = field(j, "outcomes", where);
    if (!list.is_array()) bad(where + ": 'outcomes' must be a list");
    for (const auto& o : list) {
      if (!o.is_object()) bad(where + ": every outcome must be an object {node | robot, schema, ok}");
      onlyKeys(o, {"node", "robot", "schema", "ok"}, where + " outcome");
      ExecutionOutcome out;
      if (o.contains("node")) {
        const auto& n = o.at("node");
        if (n.is_number_unsigned()) {
          out.node = n.get<std::uint32_t>();
        } else if (n.is_string() && n.get<std::string>().size() > 1 && n.get<std::string>()[0] == 'n') {
          try {
            std::size_t used = 0;
            const std::string s = n.get<std::string>().substr(1);
            out.node = static_cast<std::uint32_t>(std::stoul(s, &used));
            if (used != s.size()) throw std::invalid_argument(s);
          } catch (const std::exception&) {
            bad(where + ": outcome 'node' must be a node name n<index>, got '" + n.get<std::string>() + "'");
          }
        } else {
          bad(where + ": outcome 'node' must be a node name n<index> or an index");
        }
      } else {
        out.robot = text(o, "robot", where + " outcome");
        out.schema = text(o, "schema", where + " outcome");
      }
      const auto& ok = field(o, "ok", where + " outcome");
      if (!ok.is_boolean()) bad(where + ": outcome 'ok' must be true or false");
      out.succeeded = ok.get<bool>();
      e.outcomes.push_back(std::move(out));
    }
  } else {
    bad("unknown event '" + kind + "' (join, leave, sensor_failed, sensor_repaired, task, outcomes)");
  }
  return e;
}

nlohmann::json eventToJson(const OnlineEvent& e) {
  nlohmann::json j{{"event", eventKindName(e.kind)}};
  switch (e.kind) {
    case OnlineEvent::Kind::Join:
      j["robot"] = {{"id", e.robot.id}, {"sensors", e.robot.sensors}};
      if (!e.robot.typeLabel.empty()) j["robot"]["type"] = e.robot.typeLabel;
      break;
    case OnlineEvent::Kind::Leave: j["robot"] = e.robotId; break;
    case OnlineEvent::Kind::SensorFailed:
    case OnlineEvent::Kind::SensorRepaired:
      j["robot"] = e.robotId;
      j["sensor"] = e.sensor;
      break;
    case OnlineEvent::Kind::Task:
      j["requires"] = e.required;
      if (e.minSuccess) j["min_success"] = *e.minSuccess;
      break;
    case OnlineEvent::Kind::Outcomes: {
      if (e.plan) j["plan"] = *e.plan;
      auto list = nlohmann::json::array();
      for (const auto& o : e.outcomes) {
        nlohmann::json x;
        if (o.node)
          x["node"] = "n" + std::to_string(*o.node);
        else
          x["robot"] = o.robot, x["schema"] = o.schema;
        x["ok"] = o.succeeded;
        list.push_back(std::move(x));
      }
      j["outcomes"] = std::move(list);
      break;
    }
  }
  return j;
}

std::string describe(const OnlineEvent& e) {
  switch (e.kind) {
    case OnlineEvent::Kind::Join: return "join " + e.robot.id;
    case OnlineEvent::Kind::Leave: return "leave " + e.robotId;
    case OnlineEvent::Kind::SensorFailed: return "sensor_failed " + e.robotId + " " + e.sensor;
    case OnlineEvent::Kind::SensorRepaired: return "sensor_repaired " + e.robotId + " " + e.sensor;
    case OnlineEvent::Kind::Task: return "task";
    case OnlineEvent::Kind::Outcomes: return fmt::format("outcomes ({})", e.outcomes.size());
  }
  return "?";
}

}  // namespace sbcorla
