#include "sbcorla/chunks/chunk_json.hpp"

#include <stdexcept>

namespace sbcorla {

namespace {
std::string roleText(Role r) { return r == Role::Send ? "send" : r == Role::Receive ? "receive" : ""; }

template <class T>
T field(const nlohmann::json& j, const char* key, const char* what) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument(std::string(what) + ": missing '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(std::string(what) + ": bad '" + key + "': " + j.at(key).dump());
  }
}
}  // namespace

nlohmann::ordered_json chunkToJson(const FirstLevelChunk& c) {
  nlohmann::ordered_json j;
  j["output"] = c.outputType;
  j["robot_types"] = c.robotTypes;
  j["nodes"] = nlohmann::ordered_json::array();
  for (const auto& n : c.nodes) {
    nlohmann::ordered_json o{{"schema", n.schema}, {"robot", n.robot}};
    if (n.role != Role::None) o["role"] = roleText(n.role);
    if (n.about != kChunkNoRole) o["about"] = n.about;
    j["nodes"].push_back(std::move(o));
  }
  j["edges"] = nlohmann::ordered_json::array();
  for (const auto& e : c.edges) {
    nlohmann::ordered_json o{{"from", e.from}};
    if (e.to == kChunkOutput)
      o["to"] = "output";
    else
      o["to"] = e.to;
    o["info"] = e.info;
    j["edges"].push_back(std::move(o));
  }
  j["cost"] = c.cost;
  j["schemas"] = c.schemaCount();
  j["robots"] = c.robotCount();
  j["fingerprint"] = c.fingerprint;
  return j;
}

FirstLevelChunk chunkFromJson(const nlohmann::json& j) {
  FirstLevelChunk c;
  c.outputType = field<std::string>(j, "output", "chunk");
  c.robotTypes = field<std::vector<std::string>>(j, "robot_types", "chunk");
  if (c.robotTypes.empty()) throw std::invalid_argument("chunk: robot_types must not be empty");
  const auto roles = c.robotTypes.size();
  for (const auto& n : field<nlohmann::json>(j, "nodes", "chunk")) {
    ChunkNode node;
    node.schema = field<std::string>(n, "schema", "chunk node");
    const auto robot = field<unsigned>(n, "robot", "chunk node");
    if (robot >= roles) throw std::invalid_argument("chunk node: robot role out of range");
    node.robot = static_cast<ChunkRole>(robot);
    if (n.contains("role")) {
      const auto r = field<std::string>(n, "role", "chunk node");
      if (r != "send" && r != "receive") throw std::invalid_argument("chunk node: role must be send or receive");
      node.role = r == "send" ? Role::Send : Role::Receive;
    }
    if (n.contains("about")) {
      const auto a = field<unsigned>(n, "about", "chunk node");
      if (a >= roles) throw std::invalid_argument("chunk node: about role out of range");
      node.about = static_cast<ChunkRole>(a);
    }
    c.nodes.push_back(std::move(node));
  }
  for (const auto& e : field<nlohmann::json>(j, "edges", "chunk")) {
    ChunkEdge edge;
    const auto from = field<unsigned>(e, "from", "chunk edge");
    if (from >= c.nodes.size()) throw std::invalid_argument("chunk edge: 'from' out of range");
    edge.from = static_cast<std::uint16_t>(from);
    if (e.contains("to") && e.at("to").is_string()) {
      if (e.at("to") != "output") throw std::invalid_argument("chunk edge: 'to' must be a node or \"output\"");
      edge.to = kChunkOutput;
    } else {
      const auto to = field<unsigned>(e, "to", "chunk edge");
      if (to >= c.nodes.size()) throw std::invalid_argument("chunk edge: 'to' out of range");
      edge.to = static_cast<std::uint16_t>(to);
    }
    edge.info = field<std::string>(e, "info", "chunk edge");
    c.edges.push_back(std::move(edge));
  }
  c.cost = field<double>(j, "cost", "chunk");
  c.fingerprint = field<std::string>(j, "fingerprint", "chunk");
  return c;
}

}  // namespace sbcorla
