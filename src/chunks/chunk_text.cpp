#include "sbcorla/chunks/chunk_text.hpp"

#include <charconv>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "text_block.hpp"

namespace sbcorla {

namespace {

std::string roleName(ChunkRole r) { return r == kChunkSelf ? "self" : fmt::format("helper{}", r); }

using text_block::roleTag;
using text_block::words;

class Parser : public text_block::LineContext {
 public:
  using LineContext::LineContext;

  ChunkRole role(const std::string& w) const {
    if (w == "self") return kChunkSelf;
    unsigned value = 0;
    if (w.rfind("helper", 0) == 0) {
      const char* first = w.data() + 6;
      const char* last = w.data() + w.size();
      const auto [p, ec] = std::from_chars(first, last, value);
      if (ec == std::errc() && p == last && value >= 1 && value < kChunkNoRole) return static_cast<ChunkRole>(value);
    }
    fail(fmt::format("'{}' is not a role (self, helper1, helper2, ...)", w));
  }
};

}  // namespace

std::string chunksToText(const std::vector<FirstLevelChunk>& chunks) {
  std::string out;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const FirstLevelChunk& c = chunks[i];
    out += fmt::format("$ {} {:.17g} {} 1 {} {} self fingerprint {}\n", i, c.cost, c.schemaCount(), c.outputType,
                       c.receiverType(), c.fingerprint);
    out += fmt::format("robot {}", c.robotCount());
    for (std::size_t r = 0; r < c.robotTypes.size(); ++r)
      out += fmt::format(" {} {}", c.robotTypes[r], roleName(static_cast<ChunkRole>(r)));
    out += "\n";
    std::vector<std::string> links(c.nodes.size());
    for (const ChunkEdge& e : c.edges)
      links[e.from] +=
          e.to == kChunkOutput ? fmt::format(" -> out:{}", e.info) : fmt::format(" -> n{}:{}", e.to, e.info);
    for (std::size_t n = 0; n < c.nodes.size(); ++n) {
      const ChunkNode& node = c.nodes[n];
      out += fmt::format("n{} {} {} {} {} {}", n, node.schema, roleTag(node.role), c.robotTypes[node.robot],
                         roleName(node.robot), node.robot == kChunkSelf ? 0 : 1);
      if (node.about != kChunkNoRole) out += " about=" + roleName(node.about);
      out += links[n] + "\n";
    }
    out += "$$\n";
  }
  return out;
}

std::vector<FirstLevelChunk> chunksFromText(const std::string& text, const std::string& source) {
  Parser p(source);
  std::vector<FirstLevelChunk> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  enum { Outside, Robots, Nodes, Coalition } state = Outside;
  FirstLevelChunk c;
  std::size_t expectedNodes = 0;
  // Edges are read before the nodes they point to: resolved when the chunk ends.
  struct PendingEdge {
    std::uint16_t from;
    std::string to, info;
    int line;
  };
  std::vector<PendingEdge> pending;
  while (std::getline(in, line)) {
    p.setLine(++number);
    const auto w = words(line);
    if (state == Coalition) {  // a third-level block: coalition_text.hpp reads it
      if (w.size() == 1 && w[0] == "$$") state = Outside;
      continue;
    }
    if (state == Outside) {
      if (w.empty() || w[0][0] == '#') continue;
      if (w[0] == "$coalition") {
        state = Coalition;
        continue;
      }
      if (w[0] != "$" || w.size() != 10 || w[8] != "fingerprint")
        p.fail("expected a chunk header: $ NUMBER COST SCHEMAS 1 OUTPUT ROBOT_TYPE self fingerprint HEX");
      c = {};
      c.cost = p.number<double>(w[2], "cost");
      expectedNodes = p.number<std::size_t>(w[3], "number of schemas");
      if (w[4] != "1") p.fail("a first-level chunk has exactly 1 output, got " + w[4]);
      c.outputType = w[5];
      if (w[6].empty()) p.fail("missing robot type");
      if (p.role(w[7]) != kChunkSelf) p.fail("the header names the receiving robot's role, self");
      c.fingerprint = w[9];
      c.robotTypes = {w[6]};
      pending.clear();
      state = Robots;
      continue;
    }
    if (state == Robots) {
      if (w.size() < 2 || w[0] != "robot") p.fail("expected: robot COUNT TYPE ROLE ...");
      const auto count = p.number<std::size_t>(w[1], "number of robots");
      if (count < 1 || w.size() != 2 + 2 * count) p.fail(fmt::format("expected {} (type, role) pairs", count));
      std::vector<std::string> types(count);
      for (std::size_t r = 0; r < count; ++r) {
        if (p.role(w[3 + 2 * r]) != r)
          p.fail(fmt::format("robot {} must have role {}", r, roleName(static_cast<ChunkRole>(r))));
        types[r] = w[2 + 2 * r];
      }
      if (types[0] != c.robotTypes[0]) p.fail("the first robot must be the header's robot type");
      c.robotTypes = types;
      state = Nodes;
      continue;
    }
    if (w.size() == 1 && w[0] == "$$") {
      if (c.nodes.size() != expectedNodes)
        p.fail(fmt::format("the header announces {} schemas, the chunk has {}", expectedNodes, c.nodes.size()));
      bool output = false;
      for (const PendingEdge& e : pending) {
        p.setLine(e.line);
        std::uint16_t to = kChunkOutput;
        if (e.to == "out") {
          if (output) p.fail("a chunk has one output edge");
          output = true;
        } else {
          if (e.to.size() < 2 || e.to[0] != 'n') p.fail("a connection goes to nK or out, got '" + e.to + "'");
          to = p.number<std::uint16_t>(e.to.substr(1), "node number");
          if (to >= c.nodes.size()) p.fail("connection to a node that does not exist: " + e.to);
        }
        c.edges.push_back({e.from, to, e.info});
      }
      p.setLine(number);
      if (!output) p.fail("the chunk has no output edge (-> out:TYPE)");
      if (const auto defect = chunkDefect(c)) p.fail("the chunk is not one harvesting makes: " + *defect);
      out.push_back(std::exchange(c, {}));
      state = Outside;
      continue;
    }
    if (w.size() < 6) p.fail("expected: nK SCHEMA -|send|receive ROBOT_TYPE ROLE HELPER [about=ROLE] [-> nJ:TYPE]...");
    if (w[0] != fmt::format("n{}", c.nodes.size()))
      p.fail(fmt::format("expected node n{}, got '{}'", c.nodes.size(), w[0]));
    ChunkNode node;
    node.schema = w[1];
    if (w[2] == "send")
      node.role = Role::Send;
    else if (w[2] == "receive")
      node.role = Role::Receive;
    else if (w[2] != "-")
      p.fail("role must be -, send or receive, got '" + w[2] + "'");
    node.robot = p.role(w[4]);
    if (node.robot >= c.robotTypes.size()) p.fail("role " + w[4] + " is not in the robot line");
    if (w[3] != c.robotTypes[node.robot]) p.fail("robot type " + w[3] + " does not match role " + w[4]);
    if (w[5] != (node.robot == kChunkSelf ? "0" : "1")) p.fail("helper flag must be 1 exactly for helper roles");
    std::size_t k = 6;
    if (k < w.size() && w[k].rfind("about=", 0) == 0) {
      node.about = p.role(w[k].substr(6));
      if (node.about >= c.robotTypes.size()) p.fail("about role " + w[k].substr(6) + " is not in the robot line");
      ++k;
    }
    const auto self = static_cast<std::uint16_t>(c.nodes.size());
    for (; k < w.size(); k += 2) {
      const auto colon = k + 1 < w.size() ? w[k + 1].find(':') : std::string::npos;
      if (w[k] != "->" || colon == std::string::npos || colon + 1 == w[k + 1].size())
        p.fail("connections are written -> nK:TYPE or -> out:TYPE");
      pending.push_back({self, w[k + 1].substr(0, colon), w[k + 1].substr(colon + 1), number});
    }
    c.nodes.push_back(node);
  }
  if (state != Outside)
    p.fail(state == Coalition ? "the last coalition is not closed by $$" : "the last chunk is not closed by $$");
  return out;
}

}  // namespace sbcorla
