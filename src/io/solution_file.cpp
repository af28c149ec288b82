#include "sbcorla/io/solution_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/json_text.hpp"
#include "sbcorla/model/solution_figures.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla {

namespace {

using json = nlohmann::json;

class DocReader {
 public:
  explicit DocReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& message) const { throw InputError(source_, 0, 0, message); }

  void keys(const json& obj, const std::string& what, std::initializer_list<const char*> allowed) const {
    if (!obj.is_object()) fail(what + " must be a JSON object");
    for (const auto& item : obj.items()) {
      const std::string& key = item.key();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }))
        fail(what + ": unknown key '" + key + "'");
    }
  }

  std::string str(const json& obj, const char* key, const std::string& what, bool required) const {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail(what + ": missing '" + key + "'");
      return {};
    }
    if (!it->is_string()) fail(what + ": '" + key + "' must be a string, got " + it->dump());
    if (it->get_ref<const std::string&>().empty()) fail(what + ": '" + key + "' must not be empty");
    return it->get<std::string>();
  }

  double num(const json& value, const std::string& what) const {
    if (!value.is_number()) fail(what + " must be a number, got " + value.dump());
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(what + " must be finite");
    return v;
  }

 private:
  std::string source_;
};

}  // namespace

SolutionDocument parseSolutionText(const std::string& text, const std::string& source) {
  const json j = parseJsonText(text, source);
  DocReader r(source);
  r.keys(j, "solution",
         {"format", "algorithm", "nodes", "edges", "assigned", "complete", "cost", "success_probability", "judged_with",
          "stats"});
  const std::string format = r.str(j, "format", "solution", true);
  if (format != kSolutionFormat) r.fail(fmt::format("format must be '{}', got '{}'", kSolutionFormat, format));
  SolutionDocument doc;
  if (j.contains("algorithm")) doc.algorithm = r.str(j, "algorithm", "solution", false);
  for (const char* key : {"nodes", "edges"})
    if (!j.contains(key) || !j[key].is_array()) r.fail(std::string("solution: '") + key + "' must be a list");
  std::size_t i = 0;
  for (const auto& n : j["nodes"]) {
    const std::string what = "node #" + std::to_string(i++);
    r.keys(n, what, {"id", "robot", "schema", "role", "about"});
    SolutionDocument::Node node{r.str(n, "id", what, true), r.str(n, "robot", what, true),
                                r.str(n, "schema", what, true), r.str(n, "role", what, false),
                                r.str(n, "about", what, false)};
    if (!node.role.empty() && node.role != "send" && node.role != "receive")
      r.fail(what + " (" + node.id + "): role must be 'send' or 'receive', got '" + node.role + "'");
    doc.nodes.push_back(std::move(node));
  }
  i = 0;
  for (const auto& e : j["edges"]) {
    const std::string what = "edge #" + std::to_string(i++);
    r.keys(e, what, {"from", "to", "info"});
    doc.edges.push_back({r.str(e, "from", what, true), r.str(e, "to", what, true), r.str(e, "info", what, true)});
  }
  if (j.contains("assigned")) {
    if (!j["assigned"].is_array()) r.fail("solution: 'assigned' must be a list of robot ids");
    std::vector<std::string> ids;
    for (const auto& a : j["assigned"]) {
      if (!a.is_string()) r.fail("solution: 'assigned' must list robot ids as strings, got " + a.dump());
      ids.push_back(a.get<std::string>());
    }
    doc.assigned = std::move(ids);
  }
  if (j.contains("complete")) {
    if (!j["complete"].is_boolean()) r.fail("solution: 'complete' must be true or false");
    doc.complete = j["complete"].get<bool>();
  }
  if (j.contains("cost")) doc.cost = r.num(j["cost"], "solution: 'cost'");
  if (j.contains("success_probability"))
    doc.successProbability = r.num(j["success_probability"], "solution: 'success_probability'");
  if (j.contains("judged_with")) {
    const json& w = j["judged_with"];
    r.keys(w, "solution: 'judged_with'", {"min_success", "estimates"});
    SolutionDocument::JudgedWith judged;
    if (w.contains("min_success")) {
      const double v = r.num(w["min_success"], "judged_with: 'min_success'");
      if (!(v >= 0 && v <= 1)) r.fail(fmt::format("judged_with: 'min_success' must be in [0, 1], got {}", v));
      judged.minSuccess = v;
    }
    if (w.contains("estimates")) {
      if (!w["estimates"].is_array()) r.fail("judged_with: 'estimates' must be a list");
      i = 0;
      for (const auto& e : w["estimates"]) {
        const std::string what = "judged_with estimate #" + std::to_string(i++);
        r.keys(e, what, {"robot", "schema", "success"});
        if (!e.contains("success")) r.fail(what + ": missing 'success'");
        const double p = r.num(e["success"], what + ": 'success'");
        if (!(p > 0 && p <= 1)) r.fail(fmt::format("{}: 'success' must be in (0, 1], got {}", what, p));
        judged.estimates.push_back({r.str(e, "robot", what, true), r.str(e, "schema", what, true), p});
      }
    }
    doc.judgedWith = std::move(judged);
  }
  if (j.contains("stats")) doc.stats = j["stats"];
  return doc;
}

SolutionDocument readSolutionFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, "cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseSolutionText(ss.str(), path.string());
}

ResolvedSolution resolveSolution(const Problem& problem, const SolutionDocument& doc) {
  const Team& team = problem.team;
  ResolvedSolution out;
  auto problem_ = [&](std::string message) { out.problems.push_back({Rule::Reference, std::move(message)}); };
  std::unordered_map<std::string, std::uint32_t> index;  // node id -> instance, kNoId if unresolved
  for (const auto& n : doc.nodes) {
    if (n.id.rfind("goal:", 0) == 0) {
      problem_(fmt::format("node {}: ids starting with 'goal:' name goal nodes", n.id));
      continue;
    }
    auto robot = team.findRobot(n.robot);
    auto schema = team.findSchema(n.schema);
    std::optional<RobotId> about;
    if (!n.about.empty()) about = team.findRobot(n.about);
    if (!robot) problem_(fmt::format("node {}: unknown robot '{}'", n.id, n.robot));
    if (!schema) problem_(fmt::format("node {}: unknown schema '{}'", n.id, n.schema));
    if (!n.about.empty() && !about) problem_(fmt::format("node {}: about names unknown robot '{}'", n.id, n.about));
    const bool ok = robot && schema && (n.about.empty() || about);
    auto [it, inserted] = index.emplace(n.id, kNoId);
    if (!inserted) {
      problem_(fmt::format("node id '{}' is used twice", n.id));
      it->second = kNoId;
      continue;
    }
    if (!ok) continue;
    const Role role = n.role == "send" ? Role::Send : n.role == "receive" ? Role::Receive : Role::None;
    it->second = static_cast<std::uint32_t>(out.solution.nodes.size());
    out.solution.nodes.push_back({*robot, *schema, role, about.value_or(kNoId)});
    out.solution.labels.push_back(n.id);
  }
  auto end = [&](const std::string& name, bool& ok) -> NodeRef {
    if (name.rfind("goal:", 0) == 0) {
      if (auto r = team.findRobot(name.substr(5))) return NodeRef::goal(*r);
      problem_(fmt::format("edge end '{}': no such robot", name));
    } else if (auto it = index.find(name); it != index.end()) {
      if (it->second != kNoId) return NodeRef::instance(it->second);
    } else {
      problem_(fmt::format("edge end '{}': no node has this id", name));
    }
    ok = false;
    return {};
  };
  for (const auto& e : doc.edges) {
    bool ok = true;
    const NodeRef from = end(e.from, ok);
    const NodeRef to = end(e.to, ok);
    auto info = team.findInfoType(e.info);
    if (!info) {
      problem_(fmt::format("edge {}->{}: unknown information type '{}'", e.from, e.to, e.info));
      ok = false;
    }
    if (ok) out.solution.connect(from, to, *info);
  }
  return out;
}

std::optional<SuccessEstimates> recordedEstimates(const Problem& problem, const SolutionDocument& doc,
                                                  std::vector<Violation>& problems) {
  if (!doc.judgedWith) return std::nullopt;
  const Team& team = problem.team;
  SuccessEstimates estimates;
  std::size_t i = 0;
  for (const auto& e : doc.judgedWith->estimates) {
    const std::string what = "judged_with estimate #" + std::to_string(i++);
    const auto robot = team.findRobot(e.robot);
    const auto schema = team.findSchema(e.schema);
    if (!robot) problems.push_back({Rule::Reference, fmt::format("{}: unknown robot '{}'", what, e.robot)});
    if (!schema) problems.push_back({Rule::Reference, fmt::format("{}: unknown schema '{}'", what, e.schema)});
    if (robot && schema) estimates.set(*robot, *schema, e.success);
  }
  return estimates;
}

ValidationReport checkSolution(const Problem& given, const SolutionDocument& doc) {
  ResolvedSolution resolved = resolveSolution(given, doc);
  std::optional<Problem> judged;  // the problem with the recorded estimates
  if (auto estimates = recordedEstimates(given, doc, resolved.problems)) {
    judged = given;
    judged->estimates = std::move(*estimates);
  }
  const Problem& problem = judged ? *judged : given;
  ValidationReport report = validate(problem, resolved.solution);
  report.violations.insert(report.violations.begin(), resolved.problems.begin(), resolved.problems.end());
  if (!resolved.problems.empty()) return report;
  const SolutionFigures& f = report.figures;
  const Team& team = problem.team;
  auto ids = [&](const std::vector<std::string>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
    return out + "]";
  };
  std::vector<std::string> actual;
  for (RobotId r : f.assigned) actual.push_back(team.robot(r).id);
  auto fig = [&](std::string message) { report.violations.push_back({Rule::Figures, std::move(message)}); };
  if (doc.assigned) {
    auto reported = *doc.assigned;
    std::sort(reported.begin(), reported.end());
    auto sortedActual = actual;
    std::sort(sortedActual.begin(), sortedActual.end());
    if (reported != sortedActual) fig("reported assigned " + ids(*doc.assigned) + " != " + ids(actual));
  }
  if (doc.complete && *doc.complete != f.complete)
    fig(fmt::format("reported complete {} != {}", *doc.complete, f.complete));
  if (doc.cost && !nearlyEqual(*doc.cost, f.cost, 1e-6))
    fig(fmt::format("reported cost {} != {:.10g}", *doc.cost, f.cost));
  if (doc.successProbability && !nearlyEqual(*doc.successProbability, f.successProbability, 1e-6))
    fig(fmt::format("reported success_probability {} != {:.10g}", *doc.successProbability, f.successProbability));
  return report;
}

namespace {

/// The document's last keys: `judged_with` (a min_success or estimates) and `stats`.
void addJudgedWithAndStats(nlohmann::ordered_json& j, const Problem& problem, const nlohmann::json& stats) {
  const Team& team = problem.team;
  if (problem.task.minSuccess || !problem.estimates.empty()) {
    nlohmann::ordered_json judged = nlohmann::ordered_json::object();
    if (problem.task.minSuccess) judged["min_success"] = *problem.task.minSuccess;
    judged["estimates"] = nlohmann::ordered_json::array();
    for (const auto& [key, p] : problem.estimates.overrides())
      judged["estimates"].push_back(
          {{"robot", team.robot(key.first).id}, {"schema", team.schema(key.second).name}, {"success", p}});
    j["judged_with"] = std::move(judged);
  }
  j["stats"] = stats;
}

}  // namespace

nlohmann::ordered_json solutionToJson(const Problem& problem, const TeamSolution& solution,
                                      const std::string& algorithm, const nlohmann::json& stats) {
  const Team& team = problem.team;
  const SolutionFigures f = computeFigures(problem, solution);
  nlohmann::ordered_json j;
  j["format"] = kSolutionFormat;
  j["algorithm"] = algorithm;
  j["nodes"] = nlohmann::ordered_json::array();
  for (std::uint32_t i = 0; i < solution.nodes.size(); ++i) {
    const SchemaInstance& n = solution.nodes[i];
    nlohmann::ordered_json node;
    node["id"] = solution.name(team, NodeRef::instance(i));
    node["robot"] = team.robot(n.robot).id;
    node["schema"] = team.schema(n.schema).name;
    if (n.role != Role::None) node["role"] = std::string(roleName(n.role));
    if (n.about != kNoId) node["about"] = team.robot(n.about).id;
    j["nodes"].push_back(std::move(node));
  }
  j["edges"] = nlohmann::ordered_json::array();
  for (const SolutionEdge& e : solution.edges)
    j["edges"].push_back({{"from", solution.name(team, e.from)},
                          {"to", solution.name(team, e.to)},
                          {"info", team.infoType(e.info).name}});
  j["assigned"] = nlohmann::ordered_json::array();
  for (RobotId r : f.assigned) j["assigned"].push_back(team.robot(r).id);
  j["complete"] = f.complete;
  j["cost"] = f.cost;
  j["success_probability"] = f.successProbability;
  addJudgedWithAndStats(j, problem, stats);
  return j;
}

namespace {

/// A JSON string as nlohmann's dump writes it (its escaping, UTF-8 kept); names that need
/// no escaping, as every valid name, are only quoted.
std::string quoted(const std::string& s) {
  const bool plain = std::all_of(s.begin(), s.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x80 && c != '"' && c != '\\';
  });
  if (!plain) return nlohmann::json(s).dump();
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

}  // namespace

std::string solutionText(const Problem& problem, const TeamSolution& solution, const std::string& algorithm,
                         const nlohmann::json& stats) {
  return solutionText(problem, solution, computeFigures(problem, solution), algorithm, stats);
}

std::string solutionText(const Problem& problem, const TeamSolution& solution, const SolutionFigures& f,
                         const std::string& algorithm, const nlohmann::json& stats) {
  // The bytes of solutionToJson(...).dump(1) + "\n", written straight into one string: at
  // ten thousand robots building the document tree took a third of a second, which a
  // signal's 0.2 s cannot wait for. Each name is escaped once.
  const Team& team = problem.team;
  std::vector<std::string> robots(team.robotCount()), goals(team.robotCount()), schemas(team.schemas().size()),
      infos(team.infoTypes().size()), labels;
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    robots[r] = quoted(team.robot(r).id);
    goals[r] = quoted(solution.name(team, NodeRef::goal(r)));
  }
  for (SchemaId sc = 0; sc < schemas.size(); ++sc) schemas[sc] = quoted(team.schema(sc).name);
  for (TypeId t = 0; t < infos.size(); ++t) infos[t] = quoted(team.infoType(t).name);
  for (const std::string& label : solution.labels) labels.push_back(quoted(label));
  std::string out;
  out.reserve(64 + solution.nodes.size() * 96 + solution.edges.size() * 80 + f.assigned.size() * 12);
  const auto put = [&](std::string_view a, std::string_view b = {}, std::string_view c = {}) {
    out.append(a).append(b).append(c);
  };
  // A node's name as TeamSolution::name gives it: its label, else "n" and its index.
  const auto putName = [&](NodeRef ref) {
    if (ref.isGoal()) {
      if (ref.index < goals.size()) return put(goals[ref.index]);
      return put(quoted(solution.name(team, ref)));
    }
    if (ref.index < labels.size()) return put(labels[ref.index]);
    std::array<char, 16> digits{};
    const auto end = std::to_chars(digits.data(), digits.data() + digits.size(), ref.index).ptr;
    put("\"n", std::string_view(digits.data(), static_cast<std::size_t>(end - digits.data())), "\"");
  };
  put("{\n \"format\": ", quoted(kSolutionFormat), ",\n");
  put(" \"algorithm\": ", quoted(algorithm), ",\n");
  put(" \"nodes\": [");
  for (std::uint32_t i = 0; i < solution.nodes.size(); ++i) {
    const SchemaInstance& n = solution.nodes[i];
    put(i ? ",\n  {\n   \"id\": " : "\n  {\n   \"id\": ");
    putName(NodeRef::instance(i));
    put(",\n   \"robot\": ", robots[n.robot]);
    put(",\n   \"schema\": ", schemas[n.schema]);
    if (n.role != Role::None) put(",\n   \"role\": \"", roleName(n.role), "\"");
    if (n.about != kNoId) put(",\n   \"about\": ", robots[n.about]);
    put("\n  }");
  }
  put(solution.nodes.empty() ? "],\n" : "\n ],\n");
  put(" \"edges\": [");
  for (std::size_t i = 0; i < solution.edges.size(); ++i) {
    const SolutionEdge& e = solution.edges[i];
    put(i ? ",\n  {\n   \"from\": " : "\n  {\n   \"from\": ");
    putName(e.from);
    put(",\n   \"to\": ");
    putName(e.to);
    put(",\n   \"info\": ", infos[e.info], "\n  }");
  }
  put(solution.edges.empty() ? "],\n" : "\n ],\n");
  put(" \"assigned\": [");
  for (std::size_t i = 0; i < f.assigned.size(); ++i) put(i ? ",\n  " : "\n  ", robots[f.assigned[i]]);
  put(f.assigned.empty() ? "],\n" : "\n ],\n");
  put(" \"complete\": ", f.complete ? "true" : "false", ",\n");
  put(" \"cost\": ", nlohmann::json(f.cost).dump(), ",\n");
  put(" \"success_probability\": ", nlohmann::json(f.successProbability).dump(), ",\n");
  // What remains is small: the judged_with record and the stats, as the library dumps them.
  nlohmann::ordered_json rest = nlohmann::ordered_json::object();
  addJudgedWithAndStats(rest, problem, stats);
  const std::string tail = rest.dump(1);  // "{\n \"judged_with\": ..., \"stats\": ...\n}"
  out.append(tail, 2, std::string::npos);
  out += '\n';
  return out;
}

void writeSolutionFile(const std::filesystem::path& path, const Problem& problem, const TeamSolution& solution,
                       const std::string& algorithm, const nlohmann::json& stats) {
  writeFileAtomically(path, solutionText(problem, solution, algorithm, stats));
}

void writeSolutionFile(const std::filesystem::path& path, const Problem& problem, const TeamSolution& solution,
                       const SolutionFigures& figures, const std::string& algorithm, const nlohmann::json& stats) {
  writeFileAtomically(path, solutionText(problem, solution, figures, algorithm, stats));
}

TeamSolution readStartSolution(const Problem& problem, const std::string& path) {
  ResolvedSolution resolved = resolveSolution(problem, readSolutionFile(path));
  if (!resolved.problems.empty()) throw std::invalid_argument(path + ": " + resolved.problems.front().message);
  return std::move(resolved.solution);
}

}  // namespace sbcorla
