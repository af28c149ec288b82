#include "sbcorla/search/registry.hpp"

#include <array>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/eca_v2.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/exact/exact_solver.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/hybrid.hpp"
#include "sbcorla/search/sensor_search.hpp"

namespace sbcorla {

namespace {

void onlyKeys(const nlohmann::json& params, std::string_view algo, std::initializer_list<const char*> keys) {
  if (!params.is_object()) throw std::invalid_argument(std::string(algo) + ": parameters must be a JSON object");
  for (const auto& item : params.items()) {
    bool known = false;
    for (const char* k : keys) known = known || item.key() == k;
    if (!known) throw std::invalid_argument(std::string(algo) + ": unknown parameter '" + item.key() + "'");
  }
}

std::uint64_t count(const nlohmann::json& params, const char* key, std::uint64_t fallback) {
  if (!params.contains(key)) return fallback;
  const auto& v = params[key];
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
    throw std::invalid_argument(std::string(key) + " must be a non-negative integer, got " + v.dump());
  return v.get<std::uint64_t>();
}

double number(const nlohmann::json& params, const char* key, double fallback) {
  if (!params.contains(key)) return fallback;
  const auto& v = params[key];
  if (!v.is_number()) throw std::invalid_argument(std::string(key) + " must be a number, got " + v.dump());
  return v.get<double>();
}

std::string text(const nlohmann::json& params, const char* key, std::string fallback) {
  if (!params.contains(key)) return fallback;
  const auto& v = params[key];
  if (!v.is_string()) throw std::invalid_argument(std::string(key) + " must be a string, got " + v.dump());
  return v.get<std::string>();
}

int intParam(const nlohmann::json& params, const char* key, int fallback) {
  if (!params.contains(key)) return fallback;
  const auto& v = params[key];
  if (!v.is_number_integer()) throw std::invalid_argument(std::string(key) + " must be an integer, got " + v.dump());
  return v.get<int>();
}

EcaParams ecaParams(const nlohmann::json& p, std::string_view algo) {
  onlyKeys(p, algo, {"repo", "trials", "seed", "max_bindings"});
  EcaParams e;
  if (p.contains("repo")) {
    if (!p["repo"].is_string()) throw std::invalid_argument("repo must be a file name, got " + p["repo"].dump());
    e.repository = p["repo"].get<std::string>();
  }
  e.trials = count(p, "trials", e.trials);
  e.seed = count(p, "seed", e.seed);
  e.maxBindings = count(p, "max_bindings", e.maxBindings);
  return e;
}

const std::array<SolverEntry, 9> kSolvers{{
    {"ca", "Centralized ASyMTRe (Algorithm 1): greedy over robot orderings, anytime", {"trials", "max_local_nodes"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "ca", {"trials", "max_local_nodes"});
       CaParams c;
       c.trials = count(p, "trials", c.trials);
       c.potential.maxLocalNodes = intParam(p, "max_local_nodes", c.potential.maxLocalNodes);
       return std::make_unique<CaSolver>(c);
     }},
    {"ra", "Randomized ASyMTRe (Algorithm 2): random orderings and choices, seeded",
     {"trials", "seed", "max_local_nodes"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "ra", {"trials", "seed", "max_local_nodes"});
       RaParams r;
       r.trials = count(p, "trials", r.trials);
       r.seed = count(p, "seed", r.seed);
       r.potential.maxLocalNodes = intParam(p, "max_local_nodes", r.potential.maxLocalNodes);
       return std::make_unique<RaSolver>(r);
     }},
    {"sensors",
     "Sensor-set local search: drops, swaps or adds one sensor at a time; CA and RA serve the team with only those "
     "sensors; seeded",
     {"trials", "random_trials", "seed", "patience", "start", "max_local_nodes"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "sensors", {"trials", "random_trials", "seed", "patience", "start", "max_local_nodes"});
       SensorSearchParams s;
       s.caTrials = count(p, "trials", s.caTrials);
       s.raTrials = count(p, "random_trials", s.raTrials);
       s.seed = count(p, "seed", s.seed);
       s.patience = count(p, "patience", s.patience);
       s.startFile = text(p, "start", s.startFile);
       s.potential.maxLocalNodes = intParam(p, "max_local_nodes", s.potential.maxLocalNodes);
       return std::make_unique<SensorSearchSolver>(s);
     }},
    {"el", "Evolutionary learning (Algorithm 3): genetic algorithm over schema connections, seeded; may be partial",
     elParamNames(),
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> { return std::make_unique<ElSolver>(elParamsFromJson(p)); }},
    {"eca", "Chunk-based online search (Algorithm 5): second-level chunks from the repository, robot-type orderings",
     {"repo", "trials", "max_bindings"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       if (p.contains("seed")) throw std::invalid_argument("eca: unknown parameter 'seed' (ERA takes one)");
       return std::make_unique<ChunkSearchSolver>(ecaParams(p, "eca"), false);
     }},
    {"era", "Randomised chunk-based search: random robot-type orderings and chunk choices, seeded",
     {"repo", "trials", "seed", "max_bindings"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       return std::make_unique<ChunkSearchSolver>(ecaParams(p, "era"), true);
     }},
    {"eca2",
     "ECA v.2 (Appendix A.4): chunks serve whom they can, CA's schemas serve the rest; solves teams no chunk covers",
     {"repo", "trials", "max_bindings", "ca_trials"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "eca2", {"repo", "trials", "max_bindings", "ca_trials"});
       EcaV2Params e;
       nlohmann::json chunkKeys = p;
       chunkKeys.erase("ca_trials");
       e.eca = ecaParams(chunkKeys, "eca2");
       e.ca.trials = count(p, "ca_trials", e.ca.trials);
       return std::make_unique<EcaV2Solver>(e);
     }},
    {"hybrid",
     "Portfolio (Figure 4.6): CA, RA, EL, the exact solver and, with --repo, ECA in parallel, sharing the best "
     "solution; anytime",
     {"repo", "seed", "members", "gap", "start"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "hybrid", {"repo", "seed", "members", "gap", "start"});
       HybridParams h;
       h.gap = number(p, "gap", h.gap);
       h.startFile = text(p, "start", h.startFile);
       if (p.contains("repo")) {
         if (!p["repo"].is_string()) throw std::invalid_argument("repo must be a file name, got " + p["repo"].dump());
         h.repository = p["repo"].get<std::string>();
       }
       h.seed = count(p, "seed", h.seed);
       if (p.contains("members")) {
         if (!p["members"].is_array()) throw std::invalid_argument("members must be a list of algorithm names");
         h.members.clear();
         for (const auto& m : p["members"]) {
           if (!m.is_string()) throw std::invalid_argument("members must be algorithm names, got " + m.dump());
           h.members.push_back(m.get<std::string>());
         }
       }
       return std::make_unique<HybridSolver>(h);
     }},
    {"exact",
     "Exact optimiser: every flow of every robot and type, chosen by a MILP (CBC); proves optimality, anytime",
     {"gap", "max_flows", "max_placed", "enumeration_share", "start", "warm_start_trials", "warm_start_random_trials",
      "warm_start_share", "seed", "lagrangian_share", "lagrangian_iterations", "restricted_share", "restricted_flows",
      "sensor_search_trials", "sensor_search_share"},
     [](const nlohmann::json& p) -> std::unique_ptr<Solver> {
       onlyKeys(p, "exact", {"gap", "max_flows", "max_placed", "enumeration_share", "start", "warm_start_trials",
                             "warm_start_random_trials", "warm_start_share", "seed", "lagrangian_share",
                             "lagrangian_iterations", "restricted_share", "restricted_flows", "sensor_search_trials",
                             "sensor_search_share"});
       ExactParams e;
       e.startFile = text(p, "start", e.startFile);
       e.gap = number(p, "gap", e.gap);
       e.enumerationShare = number(p, "enumeration_share", e.enumerationShare);
       e.limits.perDemand = count(p, "max_flows", e.limits.perDemand);
       e.limits.total = count(p, "max_placed", e.limits.total);
       e.warmStartTrials = count(p, "warm_start_trials", e.warmStartTrials);
       e.warmStartRandomTrials = count(p, "warm_start_random_trials", e.warmStartRandomTrials);
       e.warmStartShare = number(p, "warm_start_share", e.warmStartShare);
       e.seed = count(p, "seed", e.seed);
       e.lagrangianShare = number(p, "lagrangian_share", e.lagrangianShare);
       e.lagrangianIterations = count(p, "lagrangian_iterations", e.lagrangianIterations);
       e.restrictedShare = number(p, "restricted_share", e.restrictedShare);
       e.restrictedFlows = count(p, "restricted_flows", e.restrictedFlows);
       e.sensorSearchTrials = count(p, "sensor_search_trials", e.sensorSearchTrials);
       e.sensorSearchShare = number(p, "sensor_search_share", e.sensorSearchShare);
       return std::make_unique<ExactSolver>(e);
     }},
}};

}  // namespace

std::span<const SolverEntry> solverRegistry() { return kSolvers; }

std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params) {
  for (const auto& e : kSolvers)
    if (e.name == name) return e.make(params);
  std::string names;
  for (const auto& e : kSolvers) names += (names.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown algorithm '" + std::string(name) + "' (available: " + names + ")");
}

}  // namespace sbcorla
