#include "sbcorla/online/accommodation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace sbcorla {
namespace {

/// The type an instance's outcome is about: what it produces, or what it sends.
TypeId evaluatedType(const Schema& s) {
  if (!s.isCommunication()) return s.output;
  return s.receive != kNoId ? s.receive : s.send;
}

bool lists(const Schema& s, TypeId type) { return std::find(s.inputs.begin(), s.inputs.end(), type) != s.inputs.end(); }

}  // namespace

void AccommodationParams::validate() const {
  if (!(std::isfinite(priorStrength) && priorStrength > 0))
    throw std::invalid_argument(fmt::format("prior strength must be a finite number > 0, got {}", priorStrength));
}

Accommodation::Accommodation(AccommodationParams params) : params_(params) { params_.validate(); }

bool Accommodation::record(const Problem& problem, RobotId robot, SchemaId schema, bool succeeded) {
  const Team& team = problem.team;
  const Schema& s = team.schema(schema);
  bool anyValuation = false, evaluated = false;
  for (SchemaId v = 0; v < team.schemas().size(); ++v) {
    const Schema& vs = team.schema(v);
    if (vs.kind != SchemaKind::Valuation) continue;
    anyValuation = true;
    if (lists(vs, evaluatedType(s)) && team.hasSchema(robot, v)) evaluated = true;
  }
  if (anyValuation && !evaluated) return false;
  const Robot& r = team.robot(robot);
  const Key key{s.name, r.type, r.id};
  const Evidence one{1, succeeded ? 1U : 0U};
  add(key, one);
  auto& fresh = new_[key];
  fresh.trials += one.trials;
  fresh.successes += one.successes;
  return true;
}

void Accommodation::add(const Key& key, Evidence e) {
  auto& mine = byRobot_[key];
  mine.trials += e.trials;
  mine.successes += e.successes;
  auto& type = byType_[{std::get<0>(key), std::get<1>(key)}];
  type.trials += e.trials;
  type.successes += e.successes;
}

bool Accommodation::mayLearn(const Problem& problem, SchemaId schema) const {
  const Team& team = problem.team;
  bool anyLearning = false;
  for (const Schema& ls : team.schemas()) {
    if (ls.kind != SchemaKind::Learning) continue;
    anyLearning = true;
    if (lists(ls, evaluatedType(team.schema(schema)))) return true;
  }
  return !anyLearning;
}

double Accommodation::estimate(const Problem& problem, RobotId robot, SchemaId schema) const {
  const Team& team = problem.team;
  const Schema& s = team.schema(schema);
  if (!params_.enabled || !mayLearn(problem, schema)) return s.success;
  const Robot& r = team.robot(robot);
  const auto t = byType_.find({s.name, r.type});
  if (t == byType_.end()) return s.success;
  Evidence own;
  if (const auto m = byRobot_.find({s.name, r.type, r.id}); m != byRobot_.end()) own = m->second;
  const double k = params_.priorStrength;
  const auto others = static_cast<double>(t->second.trials - own.trials);
  const auto othersOk = static_cast<double>(t->second.successes - own.successes);
  const double type = (k * s.success + othersOk) / (k + others);
  const double p = (k * type + static_cast<double>(own.successes)) / (k + static_cast<double>(own.trials));
  return std::clamp(p, 1e-6, 1.0);
}

SuccessEstimates Accommodation::estimates(const Problem& problem) const {
  SuccessEstimates out;
  if (!params_.enabled || byType_.empty()) return out;
  const Team& team = problem.team;
  for (RobotId r = 0; r < team.robotCount(); ++r)
    for (SchemaId s : team.schemasOf(r))
      if (byType_.contains({team.schema(s).name, team.robot(r).type})) {
        const double p = estimate(problem, r, s);
        if (p != team.schema(s).success) out.set(r, s, p);
      }
  return out;
}

nlohmann::json Accommodation::toJson() const {
  auto rows = nlohmann::json::array();
  for (const auto& [key, e] : byRobot_)
    rows.push_back({{"schema", std::get<0>(key)},
                    {"type", std::get<1>(key)},
                    {"robot", std::get<2>(key)},
                    {"trials", e.trials},
                    {"successes", e.successes}});
  return rows;
}

}  // namespace sbcorla
