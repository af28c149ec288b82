#include "sbcorla/io/problem_writer.hpp"

#include <array>
#include <string_view>

#include <fmt/format.h>

#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla {

namespace {

// Plain names are written bare unless YAML would read them as something else.
std::string scalar(std::string_view s) {
  static constexpr std::array<std::string_view, 12> special = {"null", "Null",  "NULL",  "~",     "true", "True",
                                                               "TRUE", "false", "False", "FALSE", "yes",  "no"};
  bool bare = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_');
  for (char c : s) bare = bare && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  for (auto w : special) bare = bare && s != w;
  if (bare) return std::string(s);
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string number(double v) { return fmt::format("{}", v); }

void comment(std::string& out, const std::string& header) {
  if (header.empty()) return;
  std::size_t start = 0;
  while (start <= header.size()) {
    const auto end = header.find('\n', start);
    const auto line = header.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += line.empty() ? "#\n" : "# " + line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

template <class Ids, class NameOf>
std::string list(const Ids& ids, NameOf nameOf) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + scalar(nameOf(ids[i]));
  return out + "]";
}

}  // namespace

std::string teamToYaml(const Team& team, const std::string& header) {
  std::string out;
  comment(out, header);
  if (!team.name().empty()) out += "name: " + scalar(team.name()) + "\n";
  auto sensorName = [&](SensorId s) { return team.sensor(s).name; };
  auto typeName = [&](TypeId t) { return team.infoType(t).name; };
  out += "sensors:\n";
  if (team.sensors().empty()) out.back() = ' ', out += "{}\n";
  for (const Sensor& s : team.sensors()) out += "  " + scalar(s.name) + ": {cost: " + number(s.cost) + "}\n";
  out += "info_types:\n";
  for (const InfoType& t : team.infoTypes()) {
    out += "  " + scalar(t.name) + ": {about: " + (t.about == Subject::Self ? "self" : "other");
    if (!t.doc.empty()) out += ", doc: " + scalar(t.doc);
    out += "}\n";
  }
  out += "schemas:\n";
  if (team.schemas().empty()) out.back() = ' ', out += "[]\n";
  for (const Schema& s : team.schemas()) {
    out += "  - {name: " + scalar(s.name) + ", kind: " + std::string(kindName(s.kind));
    if (!s.sensors.empty()) out += ", sensors: " + list(s.sensors, sensorName);
    if (s.isCommunication())
      out += ", send: " + scalar(typeName(s.send)) + ", receive: " + scalar(typeName(s.receive));
    else
      out += ", inputs: " + list(s.inputs, typeName) + ", output: " + scalar(typeName(s.output));
    out += ", cost: " + number(s.cost) + ", success: " + number(s.success) + "}\n";
  }
  out += "robots:\n";
  for (const Robot& r : team.robots()) {
    out += "  - {id: " + scalar(r.id) + ", sensors: " + list(r.sensors, sensorName);
    if (!r.typeLabel.empty()) out += ", type: " + scalar(r.typeLabel);
    out += "}\n";
  }
  out += fmt::format("limits:\n  max_subteam: {}\n  max_help: {}\n", team.limits().maxSubteam, team.limits().maxHelp);
  return out;
}

std::string taskToYaml(const Team& team, const Task& task, const std::string& header) {
  std::string out;
  comment(out, header);
  if (!task.name.empty()) out += "name: " + scalar(task.name) + "\n";
  out += "requires: " + list(task.required, [&](TypeId t) { return team.infoType(t).name; }) + "\n";
  if (task.minSuccess) out += "min_success: " + number(*task.minSuccess) + "\n";
  return out;
}

void writeProblemFiles(const std::filesystem::path& dir, const Problem& problem, const std::string& header) {
  // Render both before writing either (or creating the folder), so a failure leaves no
  // half-written pair.
  const std::string team = teamToYaml(problem.team, header);
  const std::string task = taskToYaml(problem.team, problem.task, header);
  std::filesystem::create_directories(dir);
  writeFileAtomically(dir / "team.yaml", team);
  writeFileAtomically(dir / "task.yaml", task);
}

}  // namespace sbcorla
