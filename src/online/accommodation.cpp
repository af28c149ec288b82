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

const ParamTable<AccommodationParams>& accommodationParamTable() {
  static const ParamTable<AccommodationParams> table = [] {
    ParamTable<AccommodationParams> t("accommodation");
    t.addFlag("accommodation", SBCORLA_FIELD(enabled),
              "plan with the success estimates outcomes give (false: count outcomes, plan with the declared success)")
        .flag("--no-accommodation", FlagKind::SetsFalse, "Count outcomes but plan with the declared success");
    t.add("prior_strength", SBCORLA_FIELD(priorStrength), above(0.0),
          "pseudo-observations of each schema's declared success", "prior strength")
        .flag("--prior-strength", FlagKind::Value,
              "Accommodation: pseudo-observations of each schema's declared success");
    t.add("forgetting", SBCORLA_FIELD(forgetting), between(0.0, 1.0, true, false),
          "weight old evidence keeps at each outcomes event (1: none forgotten)")
        .flag("--forgetting", FlagKind::Value,
              "Accommodation: weight old evidence keeps at each outcomes event, in (0,1] (1: none), so that a "
              "distrusted robot is tried again");
    t.add("optimism", SBCORLA_FIELD(optimism), between(0.0, 100.0),
          "benefit of the doubt in standard deviations: an estimate under the declared success is planned as "
          "min(declared, mean + optimism * sd)")
        .flag("--optimism", FlagKind::Value,
              "Accommodation: benefit of the doubt in standard deviations; an estimate under the declared success "
              "is planned as min(declared, mean + optimism * sd), so that a robot distrusted on few outcomes is "
              "tried again (0: the posterior mean)");
    return t;
  }();
  return table;
}

void AccommodationParams::validate() const { accommodationParamTable().check(*this); }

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
  auto& weight = weightByRobot_[key];
  weight.trials += static_cast<double>(e.trials);
  weight.successes += static_cast<double>(e.successes);
  auto& type = byType_[{std::get<0>(key), std::get<1>(key)}];
  type.trials += static_cast<double>(e.trials);
  type.successes += static_cast<double>(e.successes);
}

void Accommodation::forget() {
  if (params_.forgetting == 1) return;
  const double g = params_.forgetting;
  for (auto& [key, w] : weightByRobot_) {
    w.trials *= g;
    w.successes *= g;
  }
  // The type's weight is the sum of its robots' (one robot id may be empty), so it decays alike.
  for (auto& [key, w] : byType_) {
    w.trials *= g;
    w.successes *= g;
  }
}

std::pair<double, double> Accommodation::weighted(const Key& key) const {
  const auto it = weightByRobot_.find(key);
  return it == weightByRobot_.end() ? std::pair{0.0, 0.0} : std::pair{it->second.trials, it->second.successes};
}

void Accommodation::recordChunk(const FirstLevelChunk& chunk, bool succeeded) {
  const std::string key = chunk.key();
  auto& e = byChunk_[key];
  ++e.trials;
  e.successes += succeeded ? 1 : 0;
  auto [it, added] = newChunks_.try_emplace(key, ChunkOutcomes{chunk, 0, 0});
  ++it->second.trials;
  it->second.successes += succeeded ? 1 : 0;
}

std::vector<ChunkOutcomes> Accommodation::takeNewChunks() {
  std::vector<ChunkOutcomes> out;
  for (auto& [key, o] : newChunks_) out.push_back(std::move(o));
  newChunks_.clear();
  return out;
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

double Accommodation::posteriorMean(const Problem& problem, RobotId robot, SchemaId schema) const {
  return posterior(problem, robot, schema).mean;
}

double Accommodation::estimate(const Problem& problem, RobotId robot, SchemaId schema) const {
  const Posterior p = posterior(problem, robot, schema);
  const double declared = problem.team.schema(schema).success;
  if (params_.optimism == 0 || p.mean >= declared) return p.mean;
  const double sd = std::sqrt(p.mean * (1 - p.mean) / (p.weight + 1));
  return std::clamp(std::min(declared, p.mean + params_.optimism * sd), 1e-6, 1.0);
}

Accommodation::Posterior Accommodation::posterior(const Problem& problem, RobotId robot, SchemaId schema) const {
  const Team& team = problem.team;
  const Schema& s = team.schema(schema);
  const double k = params_.priorStrength;
  if (!params_.enabled || !mayLearn(problem, schema)) return {s.success, k};
  const Robot& r = team.robot(robot);
  const auto t = byType_.find({s.name, r.type});
  if (t == byType_.end()) return {s.success, k};
  const auto [ownTrials, ownOk] = weighted({s.name, r.type, r.id});
  // max(0, ...): the type's sum and the robot's weight decay alike, but not bit for bit.
  const double others = std::max(0.0, t->second.trials - ownTrials);
  const double othersOk = std::max(0.0, t->second.successes - ownOk);
  const double type = (k * s.success + othersOk) / (k + others);
  const double p = (k * type + ownOk) / (k + ownTrials);
  return {std::clamp(p, 1e-6, 1.0), k + ownTrials};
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
