#include "sbcorla/portfolio/registry.hpp"

#include <algorithm>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sbcorla/chunks/coalition_search.hpp"
#include "sbcorla/chunks/eca.hpp"
#include "sbcorla/chunks/eca_v2.hpp"
#include "sbcorla/evolve/el_solver.hpp"
#include "sbcorla/portfolio/hybrid.hpp"
#include "sbcorla/portfolio/warm_started_exact.hpp"
#include "sbcorla/search/asymtre.hpp"
#include "sbcorla/search/sensor_search.hpp"

namespace sbcorla {

namespace {

/// Under a task's min_success, a search whose proofs ignore the floor (every one that does
/// not opt in with provesUnderMinSuccess()) proves nothing: its Optimal becomes Feasible,
/// and its bound is dropped.
class MinSuccessGuard final : public Solver {
 public:
  explicit MinSuccessGuard(std::unique_ptr<Solver> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }
  [[nodiscard]] std::string summary(const SolveResult& result) const override { return inner_->summary(result); }
  void setIncumbentSource(IncumbentSource source) override { inner_->setIncumbentSource(std::move(source)); }
  void setHooks(SearchHooks hooks) override { inner_->setHooks(std::move(hooks)); }
  [[nodiscard]] bool provesUnderMinSuccess() const override { return inner_->provesUnderMinSuccess(); }
  [[nodiscard]] std::optional<std::string> cannotFit(const Problem& problem,
                                                     const ResourceBudget& budget) const override {
    return inner_->cannotFit(problem, budget);
  }
  SolveResult solve(const Problem& problem, const Termination& termination, const ProgressFn& progress) override {
    SolveResult r = inner_->solve(problem, termination, progress);
    if (problem.task.minSuccess && !inner_->provesUnderMinSuccess()) {
      if (r.status == SolveStatus::Optimal) r.status = SolveStatus::Feasible;
      if (r.bound) r.stats.extra["bound_ignores_min_success"] = true;
      r.bound.reset();
    }
    return r;
  }

 private:
  std::unique_ptr<Solver> inner_;
};

}  // namespace

std::unique_ptr<Solver> guardMinSuccess(std::unique_ptr<Solver> solver) {
  return std::make_unique<MinSuccessGuard>(std::move(solver));
}

namespace {

/// The repository a front end opens for a chunk search when none is named.
constexpr std::string_view kDefaultStore = "scs.db";

std::deque<SolverEntry> buildRegistry() {
  std::deque<SolverEntry> all;
  all.push_back(makeSolverEntry("ca", "Centralized ASyMTRe (Algorithm 1): greedy over robot orderings, anytime",
                                caParamTable(), [](const CaParams& p) { return std::make_unique<CaSolver>(p); }));
  all.push_back(makeSolverEntry("ra", "Randomized ASyMTRe (Algorithm 2): random orderings and choices, seeded",
                                raParamTable(), [](const RaParams& p) { return std::make_unique<RaSolver>(p); },
                                {.seeded = true}));
  all.push_back(makeSolverEntry(
      "sensors",
      "Sensor-set local search: drops, swaps or adds one sensor at a time; CA and RA serve the team "
      "with only those sensors; seeded",
      sensorSearchParamTable(), [](const SensorSearchParams& p) { return std::make_unique<SensorSearchSolver>(p); },
      {.seeded = true, .startable = true}));
  all.push_back(makeSolverEntry(
      "el",
      "Evolutionary learning (Algorithm 3): genetic algorithm over schema connections, seeded; may be "
      "partial",
      elParamTable(),
      [](const ElParams& p, const SolverContext& context) { return std::make_unique<ElSolver>(p, context.islands); },
      {.seeded = true, .reportsGenerations = true}));
  // In a portfolio, the portfolio's threads are the parallelism, and EL keeps evolving
  // after a complete solution, for cheaper ones.
  all.back().asMember = {{"threads", 1}, {"stop_when_complete", false}};
  all.push_back(makeSolverEntry(
      "eca",
      "Chunk-based online search (Algorithm 5): second-level chunks from the repository, robot-type "
      "orderings",
      ecaParamTable(),
      [](const EcaParams& p, const SolverContext& c) { return std::make_unique<ChunkSearchSolver>(p, false, c.store); },
      {.recordsChunkUse = true, .readsChunks = true}));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  all.push_back(makeSolverEntry(
      "era", "Randomised chunk-based search: random robot-type orderings and chunk choices, seeded", eraParamTable(),
      [](const EcaParams& p, const SolverContext& c) { return std::make_unique<ChunkSearchSolver>(p, true, c.store); },
      {.seeded = true, .recordsChunkUse = true, .readsChunks = true}));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  all.push_back(makeSolverEntry(
      "eca2",
      "ECA v.2 (Appendix A.4): chunks serve whom they can, CA's schemas serve the rest; solves teams "
      "no chunk covers",
      ecaV2ParamTable(),
      [](const EcaV2Params& p, const SolverContext& c) { return std::make_unique<EcaV2Solver>(p, c.store); },
      {.recordsChunkUse = true, .readsChunks = true}));
  all.back().store = StoreUse::Reads;
  all.back().defaultStore = kDefaultStore;
  all.push_back(makeSolverEntry(
      "eca3",
      "Coalition chunks (the third level): learned coalitions laid onto robots that can play their "
      "roles, CA's schemas serve the rest; anytime over template orders, seeded",
      eca3ParamTable(),
      [](const Eca3Params& p, const SolverContext& c) { return std::make_unique<CoalitionSearchSolver>(p, c.store); },
      {.seeded = true, .recordsChunkUse = true}));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  // In a portfolio its first packings are what it adds; the other members get the cores.
  all.back().asMember = {{"orderings", 256}};
  std::string members;
  const std::vector<std::string> defaults = HybridParams{}.members;
  for (std::size_t i = 0; i < defaults.size(); ++i)
    members += (i == 0 ? "" : (i + 1 == defaults.size() ? " and " : ", ")) + defaults[i];
  all.push_back(makeSolverEntry(
      "hybrid",
      "Portfolio (Figure 4.6): " + members +
          " in parallel (the chunk searches when a repository is given), sharing the best solution; "
          "anytime",
      hybridParamTable(), [](const HybridParams& p) { return std::make_unique<HybridSolver>(p); },
      {.seeded = true, .startable = true, .provesBounds = true, .portfolioMember = false, .portfolio = true}));
  // The members' own parameters (`NAME.KEY`) go to them, not through the portfolio's table.
  all.back().store = StoreUse::Reads;  // its chunk searches join when it has a store
  all.back().make = [](const nlohmann::json& params, const SolverContext& context) -> std::unique_ptr<Solver> {
    auto [own, members] = splitMemberParams(*findSolver("hybrid"), params);
    HybridParams p = hybridParamTable().fromJson(own);
    for (const auto& [name, keys] : members.items()) try {
        static_cast<void>(findSolver(name)->make(keys, {}));  // its table checks them now, not when it starts
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("hybrid: " + name + ": " + e.what());
      }
    p.memberParams = std::move(members);
    p.validate();
    return guardMinSuccess(std::make_unique<HybridSolver>(std::move(p), context.store));
  };
  all.push_back(makeSolverEntry(
      "exact",
      "Exact optimiser: every flow of every robot and type, chosen by a MILP (CBC), from CA, RA and "
      "sensor-search starts; proves optimality, anytime",
      warmStartParamTable(), [](const WarmStartParams& p) { return std::make_unique<WarmStartedExactSolver>(p); },
      {.seeded = true, .startable = true, .provesBounds = true}));
  return all;
}

std::deque<SolverEntry>& registry() {
  static std::deque<SolverEntry> all = buildRegistry();
  return all;
}

bool hasKey(const SolverEntry& e, std::string_view key) {
  return std::any_of(e.parameters.begin(), e.parameters.end(), [&](const ParamInfo& p) { return p.key == key; });
}

/// For `NAME.KEY`: the member entry NAME and KEY; nullopt when `key` has no dot.
std::optional<std::pair<const SolverEntry*, std::string>> memberKey(std::string_view key) {
  const auto dot = key.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  return std::pair{findSolver(key.substr(0, dot)), std::string(key.substr(dot + 1))};
}

}  // namespace

bool SolverEntry::accepts(std::string_view key) const {
  if (hasKey(*this, key)) return true;
  if (!can.portfolio) return false;
  const auto member = memberKey(key);
  return member && member->first && member->first->can.portfolioMember && member->first->accepts(member->second);
}

void registerSolver(SolverEntry entry) {
  if (entry.name.empty() || !entry.make || !entry.valueFromText)
    throw std::invalid_argument("registerSolver: an entry needs a name, make and valueFromText");
  if (entry.name.find('.') != std::string::npos)
    throw std::invalid_argument("registerSolver: '" + entry.name + "': a name may not contain '.'");
  if (findSolver(entry.name)) throw std::invalid_argument("registerSolver: '" + entry.name + "' is already registered");
  const auto declares = [&](bool can, std::string_view key, std::string_view capability) {
    if (can != hasKey(entry, key))
      throw std::logic_error(fmt::format("registerSolver: '{}' {} {} but its parameters {} '{}'", entry.name,
                                         can ? "declares" : "does not declare", capability, can ? "have no" : "have",
                                         key));
  };
  declares(entry.can.seeded, "seed", "seeded");
  declares(entry.can.startable, "start", "startable");
  registry().push_back(std::move(entry));
}

const std::deque<SolverEntry>& solverRegistry() { return registry(); }

std::pair<nlohmann::json, nlohmann::json> splitMemberParams(const SolverEntry& entry, const nlohmann::json& params) {
  if (!params.is_object()) throw std::invalid_argument(entry.name + ": parameters must be a JSON object");
  nlohmann::json own = nlohmann::json::object(), members = nlohmann::json::object();
  for (const auto& [key, value] : params.items()) {
    const auto member = memberKey(key);
    if (!member) {
      own[key] = value;
      continue;
    }
    const auto& [m, inner] = *member;
    if (!m || !m->can.portfolioMember)
      throw std::invalid_argument(
          fmt::format("{}: '{}' names no solver that can be a member (members: {})", entry.name, key, solverNames()));
    if (!m->accepts(inner)) {
      std::string keys;
      for (const ParamInfo& k : m->parameters) keys += (keys.empty() ? "" : ", ") + k.key;
      throw std::invalid_argument(
          fmt::format("{}: '{}': {} has no parameter '{}' (it has: {})", entry.name, key, m->name, inner, keys));
    }
    members[m->name][inner] = value;
  }
  return {own, members};
}

nlohmann::json settingValue(const SolverEntry& entry, const std::string& key, std::string_view text) {
  if (hasKey(entry, key)) return entry.valueFromText(key, text);
  if (const auto member = memberKey(key); member && member->first && entry.can.portfolio)
    return settingValue(*member->first, member->second, text);
  return entry.valueFromText(key, text);  // throws, naming the keys the entry has
}

const SolverEntry* findSolver(std::string_view name) {
  for (const SolverEntry& e : registry())
    if (e.name == name) return &e;
  return nullptr;
}

std::string solverNames() {
  std::string names;
  for (const SolverEntry& e : registry()) names += (names.empty() ? "" : ", ") + std::string(e.name);
  return names;
}

std::string solversWith(bool SolverCapabilities::*can) {
  std::string names;
  for (const SolverEntry& e : registry())
    if (e.can.*can) names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params, const SolverContext& context) {
  if (const SolverEntry* e = findSolver(name)) return e->make(params, context);
  throw std::invalid_argument("unknown algorithm '" + std::string(name) + "' (available: " + solverNames() + ")");
}

std::string parameterSectionMarkdown(std::string_view name, std::string_view summary,
                                     const std::vector<ParamInfo>& parameters) {
  std::string out = fmt::format("## `{}`\n\n{}.\n\n", name, summary);
  out += "| key | type | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const ParamInfo& p : parameters)
    out += fmt::format("| `{}` | {} | {} | `{}` | {} |\n", p.key, p.type, p.range.empty() ? "any" : p.range,
                       p.defaultValue, p.help);
  return out + "\n";
}

std::string parametersMarkdown() {
  std::string out;
  for (const SolverEntry& e : registry()) {
    out += parameterSectionMarkdown(e.name, e.summary, e.parameters);
    if (e.can.portfolio)
      out +=
          "Each member's own parameters are given as `NAME.KEY` (`--set ra.unserved_first=0.3`); they override "
          "what the portfolio passes it.\n\n";
  }
  return out;
}

}  // namespace sbcorla
