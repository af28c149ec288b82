#include "sbcorla/chunks/coalition_text.hpp"

#include <charconv>
#include <sstream>

#include <fmt/format.h>

#include "text_block.hpp"

namespace sbcorla {

namespace {

std::string roleName(std::size_t role) { return fmt::format("r{}", role); }

using text_block::roleTag;
using text_block::words;

class Reader : public text_block::LineContext {
 public:
  using LineContext::LineContext;
  ChunkRole role(const std::string& w, std::size_t roles) const {
    if (w.size() < 2 || w[0] != 'r') fail(fmt::format("'{}' is not a role (r0, r1, ...)", w));
    const auto r = number<unsigned>(w.substr(1), "role number");
    if (r >= roles) fail(fmt::format("role {} is not in the robot line", w));
    return static_cast<ChunkRole>(r);
  }
};

}  // namespace

std::string coalitionsToText(const std::vector<CoalitionTemplate>& templates) {
  std::string out;
  for (std::size_t i = 0; i < templates.size(); ++i) {
    const CoalitionTemplate& c = templates[i];
    const FirstLevelChunk& g = c.graph;
    out += fmt::format("$coalition {} {:.17g} {} {} {} fingerprint {}\n", i, c.cost(), g.nodes.size(), c.robotCount(),
                       c.servedCount(), g.fingerprint);
    out += fmt::format("robot {}", c.robotCount());
    for (std::size_t r = 0; r < g.robotTypes.size(); ++r) out += fmt::format(" {} {}", g.robotTypes[r], roleName(r));
    out += "\n";
    std::vector<std::string> links(g.nodes.size());
    for (const ChunkEdge& e : g.edges) links[e.from] += fmt::format(" -> n{}:{}", e.to, e.info);
    for (const CoalitionGoal& goal : c.goals)
      links[goal.node] += fmt::format(" -> goal:{}:{}", roleName(goal.robot), goal.info);
    for (std::size_t n = 0; n < g.nodes.size(); ++n) {
      const ChunkNode& node = g.nodes[n];
      out += fmt::format("n{} {} {} {} {}", n, node.schema, roleTag(node.role), g.robotTypes[node.robot],
                         roleName(node.robot));
      if (node.about != kChunkNoRole) out += " about=" + roleName(node.about);
      out += links[n] + "\n";
    }
    out += "$$\n";
  }
  return out;
}

std::vector<CoalitionTemplate> coalitionsFromText(const std::string& text, const std::string& source) {
  Reader p(source);
  std::vector<CoalitionTemplate> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  enum { Outside, OtherBlock, Robots, Nodes } state = Outside;
  CoalitionTemplate c;
  std::size_t expectedNodes = 0, expectedRoles = 0;
  struct Pending {
    std::uint16_t from;
    std::string to;
    int line;
  };
  std::vector<Pending> pending;
  while (std::getline(in, line)) {
    p.setLine(++number);
    const auto w = words(line);
    if (state == OtherBlock) {  // a first-level chunk: chunk_text.hpp reads it
      if (w.size() == 1 && w[0] == "$$") state = Outside;
      continue;
    }
    if (state == Outside) {
      if (w.empty() || w[0][0] == '#') continue;
      if (w[0] != "$coalition") {
        state = OtherBlock;
        continue;
      }
      if (w.size() != 8 || w[6] != "fingerprint")
        p.fail("expected a coalition header: $coalition NUMBER COST SCHEMAS ROBOTS SERVED fingerprint HEX");
      c = {};
      c.graph.cost = p.number<double>(w[2], "cost");
      expectedNodes = p.number<std::size_t>(w[3], "number of schemas");
      expectedRoles = p.number<std::size_t>(w[4], "number of robots");
      c.graph.fingerprint = w[7];
      pending.clear();
      state = Robots;
      continue;
    }
    if (state == Robots) {
      if (w.size() < 2 || w[0] != "robot") p.fail("expected: robot COUNT TYPE ROLE ...");
      const auto count = p.number<std::size_t>(w[1], "number of robots");
      if (count < 1 || count != expectedRoles || w.size() != 2 + 2 * count)
        p.fail(fmt::format("expected {} (type, role) pairs", expectedRoles));
      for (std::size_t r = 0; r < count; ++r) {
        if (p.role(w[3 + 2 * r], count) != r) p.fail(fmt::format("robot {} must have role r{}", r, r));
        c.graph.robotTypes.push_back(w[2 + 2 * r]);
      }
      state = Nodes;
      continue;
    }
    const std::size_t roles = c.graph.robotTypes.size();
    if (w.size() == 1 && w[0] == "$$") {
      if (c.graph.nodes.size() != expectedNodes)
        p.fail(
            fmt::format("the header announces {} schemas, the coalition has {}", expectedNodes, c.graph.nodes.size()));
      for (const Pending& e : pending) {
        p.setLine(e.line);
        const auto colon = e.to.find(':');
        const std::string target = e.to.substr(0, colon), info = e.to.substr(colon + 1);
        if (target == "goal") {
          const auto second = info.find(':');
          if (second == std::string::npos || second + 1 == info.size()) p.fail("goals are written -> goal:ROLE:TYPE");
          c.goals.push_back({e.from, p.role(info.substr(0, second), roles), info.substr(second + 1)});
          continue;
        }
        if (target.size() < 2 || target[0] != 'n') p.fail("a connection goes to nK or goal:ROLE, got '" + target + "'");
        const auto to = p.number<std::uint16_t>(target.substr(1), "node number");
        if (to >= c.graph.nodes.size()) p.fail("connection to a node that does not exist: " + target);
        c.graph.edges.push_back({e.from, to, info});
      }
      p.setLine(number);
      if (c.goals.empty()) p.fail("the coalition gives no robot anything (no -> goal:ROLE:TYPE)");
      std::sort(c.goals.begin(), c.goals.end(), [](const CoalitionGoal& a, const CoalitionGoal& b) {
        return std::tie(a.robot, a.info, a.node) < std::tie(b.robot, b.info, b.node);
      });
      if (const auto defect = coalitionDefect(c))
        p.fail("the coalition template is not one harvesting makes: " + *defect);
      out.push_back(std::exchange(c, {}));
      state = Outside;
      continue;
    }
    if (w.size() < 5) p.fail("expected: nK SCHEMA -|send|receive ROBOT_TYPE ROLE [about=ROLE] [-> nJ:TYPE]...");
    if (w[0] != fmt::format("n{}", c.graph.nodes.size()))
      p.fail(fmt::format("expected node n{}, got '{}'", c.graph.nodes.size(), w[0]));
    ChunkNode node;
    node.schema = w[1];
    if (w[2] == "send")
      node.role = Role::Send;
    else if (w[2] == "receive")
      node.role = Role::Receive;
    else if (w[2] != "-")
      p.fail("role must be -, send or receive, got '" + w[2] + "'");
    node.robot = p.role(w[4], roles);
    if (w[3] != c.graph.robotTypes[node.robot]) p.fail("robot type " + w[3] + " does not match role " + w[4]);
    std::size_t k = 5;
    if (k < w.size() && w[k].rfind("about=", 0) == 0) node.about = p.role(w[k++].substr(6), roles);
    const auto self = static_cast<std::uint16_t>(c.graph.nodes.size());
    for (; k < w.size(); k += 2) {
      const auto colon = k + 1 < w.size() ? w[k + 1].find(':') : std::string::npos;
      if (w[k] != "->" || colon == std::string::npos || colon + 1 == w[k + 1].size())
        p.fail("connections are written -> nK:TYPE or -> goal:ROLE:TYPE");
      pending.push_back({self, w[k + 1], number});
    }
    c.graph.nodes.push_back(node);
  }
  if (state == Robots || state == Nodes) p.fail("the last coalition is not closed by $$");
  return out;
}

}  // namespace sbcorla
