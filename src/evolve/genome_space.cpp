#include "sbcorla/evolve/genome_space.hpp"

#include <algorithm>
#include <stdexcept>

namespace sbcorla {

namespace {

// Compressed adjacency: ids grouped by key, in the order `less` gives within a group.
template <class Key, class Less>
void groupBy(std::size_t groups, std::size_t count, Key key, Less less, std::vector<std::uint32_t>& begin,
             std::vector<std::uint32_t>& ids) {
  begin.assign(groups + 1, 0);
  for (std::uint32_t c = 0; c < count; ++c) ++begin[key(c) + 1];
  for (std::size_t g = 0; g < groups; ++g) begin[g + 1] += begin[g];
  ids.assign(count, 0);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::uint32_t c = 0; c < count; ++c) ids[fill[key(c)]++] = c;
  for (std::size_t g = 0; g < groups; ++g) std::sort(ids.begin() + begin[g], ids.begin() + begin[g + 1], less);
}

}  // namespace

GenomeSpace::GenomeSpace(const Problem& problem) : problem_(&problem) {
  const Team& team = problem.team;
  const std::size_t n = team.robotCount();
  if (n >= (1u << 24)) throw std::invalid_argument("EL supports at most 16777215 robots");

  receiveInputs_.resize(team.schemas().size());
  for (SchemaId s = 0; s < team.schemas().size(); ++s)
    if (team.schema(s).isCommunication()) receiveInputs_[s] = {team.schema(s).send};

  robotBegin_.reserve(n + 1);
  for (RobotId r = 0; r < n; ++r) {
    robotBegin_.push_back(static_cast<std::uint32_t>(nodes_.size()));
    for (SchemaId s : team.schemasOf(r)) {
      if (team.schema(s).isCommunication()) {
        nodes_.push_back({r, s, Role::Send});
        nodes_.push_back({r, s, Role::Receive});
      } else {
        nodes_.push_back({r, s, Role::None});
      }
    }
  }
  robotBegin_.push_back(static_cast<std::uint32_t>(nodes_.size()));
  goalBase_ = static_cast<std::uint32_t>(nodes_.size());
  for (RobotId r = 0; r < n; ++r) nodes_.push_back({r, kNoId, Role::None});

  relational_.resize(nodes_.size(), 0);
  standaloneCost_.resize(nodes_.size(), 0.0);
  for (std::uint32_t id = 0; id < goalBase_; ++id) {
    const GenomeNode& g = nodes_[id];
    relational_[id] = team.isRelational(g.schema, g.role) ? 1 : 0;
    const Schema& schema = team.schema(g.schema);
    double cost = schema.cost;
    for (SensorId s : schema.sensors) cost += team.sensor(s).cost;
    standaloneCost_[id] = cost;
  }

  const auto& required = problem.task.required;
  for (RobotId r = 0; r < n; ++r) {
    const auto [first, last] = nodesOf(r);
    for (std::uint32_t a = first; a < last; ++a) {
      const TypeId out = outputOf(a);
      if (out == kNoId) continue;  // send nodes feed links only
      for (std::uint32_t b = first; b < last; ++b) {
        if (a == b || nodes_[b].role == Role::Receive) continue;
        const auto in = inputsOf(b);
        if (std::find(in.begin(), in.end(), out) != in.end())
          connections_.push_back({a, b, out, ConnectionKind::Local});
      }
      if (std::find(required.begin(), required.end(), out) != required.end())
        connections_.push_back({a, goalNode(r), out, ConnectionKind::Goal});
    }
  }
  linkBegin_ = static_cast<std::uint32_t>(connections_.size());
  for (RobotId j = 0; j < n; ++j) {
    const auto [first, last] = nodesOf(j);
    for (std::uint32_t s = first; s < last; ++s) {
      if (nodes_[s].role != Role::Send) continue;
      const TypeId type = team.schema(nodes_[s].schema).send;
      for (RobotId i = 0; i < n; ++i) {
        if (i == j) continue;
        const std::uint32_t receive = find(i, nodes_[s].schema, Role::Receive);
        if (receive != kNoId) connections_.push_back({s, receive, type, ConnectionKind::Link});
      }
    }
  }

  const auto byTypeThenFrom = [this](std::uint32_t x, std::uint32_t y) {
    const Connection& a = connections_[x];
    const Connection& b = connections_[y];
    return a.type != b.type ? a.type < b.type : a.from < b.from;
  };
  groupBy(
      nodes_.size(), connections_.size(), [this](std::uint32_t c) { return connections_[c].to; }, byTypeThenFrom,
      inBegin_, inIds_);
  groupBy(
      nodes_.size(), connections_.size(), [this](std::uint32_t c) { return connections_[c].from; },
      std::less<std::uint32_t>{}, outBegin_, outIds_);
}

std::uint32_t GenomeSpace::find(RobotId robot, SchemaId schema, Role role) const {
  if (robot + 1 >= robotBegin_.size()) return kNoId;
  const auto first = nodes_.begin() + robotBegin_[robot];
  const auto last = nodes_.begin() + robotBegin_[robot + 1];
  const auto it = std::lower_bound(first, last, std::pair{schema, role}, [](const GenomeNode& g, const auto& key) {
    return g.schema != key.first ? g.schema < key.first : g.role < key.second;
  });
  if (it == last || it->schema != schema || it->role != role) return kNoId;
  return static_cast<std::uint32_t>(it - nodes_.begin());
}

std::span<const std::uint32_t> GenomeSpace::incoming(std::uint32_t node) const {
  return {inIds_.data() + inBegin_[node], inBegin_[node + 1] - inBegin_[node]};
}

std::span<const std::uint32_t> GenomeSpace::outgoing(std::uint32_t node) const {
  return {outIds_.data() + outBegin_[node], outBegin_[node + 1] - outBegin_[node]};
}

std::uint32_t GenomeSpace::findConnection(std::uint32_t from, std::uint32_t to) const {
  // Outgoing connections are in id order, which is also ascending `to` (see the constructor).
  const auto out = outgoing(from);
  const auto it = std::lower_bound(out.begin(), out.end(), to,
                                   [this](std::uint32_t c, std::uint32_t key) { return connections_[c].to < key; });
  return it != out.end() && connections_[*it].to == to ? *it : kNoId;
}

TypeId GenomeSpace::outputOf(std::uint32_t node) const {
  const GenomeNode& g = nodes_[node];
  if (g.isGoal()) return kNoId;
  return problem_->team.outputOf(g.schema, g.role);
}

std::span<const TypeId> GenomeSpace::inputsOf(std::uint32_t node) const {
  const GenomeNode& g = nodes_[node];
  if (g.isGoal()) return problem_->task.required;
  if (g.role == Role::Receive) return receiveInputs_[g.schema];
  return problem_->team.inputsOf(g.schema, g.role);
}

}  // namespace sbcorla
