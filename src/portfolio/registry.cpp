#include "sbcorla/portfolio/registry.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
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
  [[nodiscard]] Solver& underlying() override { return inner_->underlying(); }
  [[nodiscard]] bool provesUnderMinSuccess() const override { return inner_->provesUnderMinSuccess(); }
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

/// An entry whose parameters are those of `table` and whose solver is `build(params, context)`.
template <class P, class Build>
SolverEntry entry(std::string_view name, std::string summary, const ParamTable<P>& table, Build build) {
  SolverEntry e;
  e.name = name;
  e.summary = std::move(summary);
  e.parameters = table.info();
  e.make = [&table, build](const nlohmann::json& params, const SolverContext& context) -> std::unique_ptr<Solver> {
    return guardMinSuccess(build(table.fromJson(params), context));
  };
  e.valueFromText = [&table](const std::string& key, std::string_view text) { return table.valueFromText(key, text); };
  return e;
}

/// The repository a front end opens for a chunk search when none is named.
constexpr std::string_view kDefaultStore = "scs.db";

std::vector<SolverEntry> buildRegistry() {
  std::vector<SolverEntry> all;
  all.push_back(entry("ca", "Centralized ASyMTRe (Algorithm 1): greedy over robot orderings, anytime", caParamTable(),
                      [](const CaParams& p, const SolverContext&) { return std::make_unique<CaSolver>(p); }));
  all.push_back(entry("ra", "Randomized ASyMTRe (Algorithm 2): random orderings and choices, seeded", raParamTable(),
                      [](const RaParams& p, const SolverContext&) { return std::make_unique<RaSolver>(p); }));
  all.push_back(entry("sensors",
                      "Sensor-set local search: drops, swaps or adds one sensor at a time; CA and RA serve the team "
                      "with only those sensors; seeded",
                      sensorSearchParamTable(), [](const SensorSearchParams& p, const SolverContext&) {
                        return std::make_unique<SensorSearchSolver>(p);
                      }));
  all.push_back(entry("el",
                      "Evolutionary learning (Algorithm 3): genetic algorithm over schema connections, seeded; may be "
                      "partial",
                      elParamTable(),
                      [](const ElParams& p, const SolverContext&) { return std::make_unique<ElSolver>(p); }));
  // In a portfolio, the portfolio's threads are the parallelism, and EL keeps evolving
  // after a complete solution, for cheaper ones.
  all.back().asMember = {{"threads", 1}, {"stop_when_complete", false}};
  all.push_back(entry("eca",
                      "Chunk-based online search (Algorithm 5): second-level chunks from the repository, robot-type "
                      "orderings",
                      ecaParamTable(), [](const EcaParams& p, const SolverContext& c) {
                        return std::make_unique<ChunkSearchSolver>(p, false, c.store);
                      }));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  all.back().recordsChunkUse = true;
  all.push_back(entry("era", "Randomised chunk-based search: random robot-type orderings and chunk choices, seeded",
                      eraParamTable(), [](const EcaParams& p, const SolverContext& c) {
                        return std::make_unique<ChunkSearchSolver>(p, true, c.store);
                      }));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  all.back().recordsChunkUse = true;
  all.push_back(entry("eca2",
                      "ECA v.2 (Appendix A.4): chunks serve whom they can, CA's schemas serve the rest; solves teams "
                      "no chunk covers",
                      ecaV2ParamTable(), [](const EcaV2Params& p, const SolverContext& c) {
                        return std::make_unique<EcaV2Solver>(p, c.store);
                      }));
  all.back().store = StoreUse::Reads;
  all.back().defaultStore = kDefaultStore;
  all.back().recordsChunkUse = true;
  all.push_back(entry("eca3",
                      "Coalition chunks (the third level): learned coalitions laid onto robots that can play their "
                      "roles, CA's schemas serve the rest; anytime over template orders, seeded",
                      eca3ParamTable(), [](const Eca3Params& p, const SolverContext& c) {
                        return std::make_unique<CoalitionSearchSolver>(p, c.store);
                      }));
  all.back().store = StoreUse::Requires;
  all.back().defaultStore = kDefaultStore;
  all.back().recordsChunkUse = true;
  // In a portfolio its first packings are what it adds; the other members get the cores.
  all.back().asMember = {{"orderings", 256}};
  std::string members;
  const std::vector<std::string> defaults = HybridParams{}.members;
  for (std::size_t i = 0; i < defaults.size(); ++i)
    members += (i == 0 ? "" : (i + 1 == defaults.size() ? " and " : ", ")) + defaults[i];
  all.push_back(entry("hybrid",
                      "Portfolio (Figure 4.6): " + members +
                          " in parallel (the chunk searches when a repository is given), sharing the best solution; "
                          "anytime",
                      hybridParamTable(), [](const HybridParams& p, const SolverContext& c) {
                        return std::make_unique<HybridSolver>(p, c.store);
                      }));
  all.back().store = StoreUse::Reads;  // its chunk searches join when it has a store
  all.push_back(entry("exact",
                      "Exact optimiser: every flow of every robot and type, chosen by a MILP (CBC), from CA, RA and "
                      "sensor-search starts; proves optimality, anytime",
                      warmStartParamTable(), [](const WarmStartParams& p, const SolverContext&) {
                        return std::make_unique<WarmStartedExactSolver>(p);
                      }));
  return all;
}

const std::vector<SolverEntry>& registry() {
  static const std::vector<SolverEntry> all = buildRegistry();
  return all;
}

}  // namespace

bool SolverEntry::accepts(std::string_view key) const {
  return std::any_of(parameters.begin(), parameters.end(), [&](const ParamInfo& p) { return p.key == key; });
}

std::span<const SolverEntry> solverRegistry() { return registry(); }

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

std::unique_ptr<Solver> makeSolver(std::string_view name, const nlohmann::json& params, const SolverContext& context) {
  if (const SolverEntry* e = findSolver(name)) return e->make(params, context);
  throw std::invalid_argument("unknown algorithm '" + std::string(name) + "' (available: " + solverNames() + ")");
}

std::string parametersMarkdown() {
  std::string out;
  for (const SolverEntry& e : registry()) {
    out += fmt::format("## `{}`\n\n{}.\n\n", e.name, e.summary);
    out += "| key | type | range | default | meaning |\n|---|---|---|---|---|\n";
    for (const ParamInfo& p : e.parameters)
      out += fmt::format("| `{}` | {} | {} | `{}` | {} |\n", p.key, p.type, p.range.empty() ? "any" : p.range,
                         p.defaultValue, p.help);
    out += "\n";
  }
  return out;
}

}  // namespace sbcorla
