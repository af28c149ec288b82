#include "solver_flags.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "validators.hpp"

namespace sbcorla::cli {

std::string algorithmsTaking(std::string_view key) {
  return algorithmsWhere([key](const SolverEntry& e) { return e.accepts(key); });
}

std::string algorithmsWhere(const std::function<bool(const SolverEntry&)>& has) {
  std::vector<std::string> names;
  for (const SolverEntry& e : solverRegistry())
    if (has(e)) names.emplace_back(e.name);
  std::sort(names.begin(), names.end());
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : (i + 1 == names.size() ? " and " : ", ")) + names[i];
  return out;
}

void addParamFlags(CLI::App* app, const std::vector<ParamInfo>& params, const std::string& group, ParamFlags& flags) {
  for (const ParamInfo& p : params) {
    const bool seen = std::any_of(flags.begin(), flags.end(), [&](const auto& f) { return f->key == p.key; });
    if (p.flag.empty() || seen) continue;
    auto flag = std::make_unique<ParamFlag>();
    flag->key = p.key;
    flag->kind = p.flagKind;
    const std::string help = p.flagHelp.empty() ? p.help : p.flagHelp;
    if (p.flagKind == FlagKind::Value)
      flag->option = app->add_option(p.flag, flag->text, help)->default_str(p.defaultValue)->group(group);
    else
      flag->option = app->add_flag(p.flag, help)->group(group);
    flags.push_back(std::move(flag));
  }
}

nlohmann::json flagValue(const ParamFlag& f,
                         const std::function<nlohmann::json(const std::string&, std::string_view)>& fromText) {
  switch (f.kind) {
    case FlagKind::SetsTrue: return true;
    case FlagKind::SetsFalse: return false;
    case FlagKind::Value: break;
  }
  return fromText(f.key, f.text);
}

void addSolverFlags(CLI::App* app, SolverFlags& flags) {
  for (const SolverEntry& entry : solverRegistry())
    addParamFlags(app, entry.parameters, fmt::format("--algo {} parameters", entry.name), flags.flags);
  app->add_flag("-f,--need-sum-schema", flags.needSumSchema,
                "NEED_SUM_SCHEMA: print the number of schema instances of the EL graph (SUM_SCHEMA) and exit; -n "
                "NUM_R and -s SUM_SCHEMA are computed from the team, not given")
      ->group("--algo el parameters");
  app->add_option("-a,--mss", flags.maxSubteam, "MSS: max sub-team size (default: the team's limits)")
      ->check(positiveFinite())
      ->group("Limits (every algorithm)");
  app->add_option("-b,--mth", flags.maxHelp, "MTH: robots one robot may help at most (default: the team's limits)")
      ->check(positiveFinite())
      ->group("Limits (every algorithm)");
}

std::optional<std::string> applySolverFlags(const SolverEntry& entry, const SolverFlags& flags,
                                            nlohmann::json& params) {
  for (const auto& flag : flags.flags) {
    if (flag->option->count() == 0) continue;
    if (!entry.accepts(flag->key))
      return fmt::format("{} applies to --algo {} only (got --algo {})", flag->option->get_name(),
                         algorithmsTaking(flag->key), entry.name);
    params[flag->key] = flagValue(*flag, entry.valueFromText);
  }
  return std::nullopt;
}

SearchHooks reportingHooks(const Team& team, bool showProgress, std::vector<GenerationReport>* trace) {
  SearchHooks hooks;
  hooks.warning = [](const std::string& m) { fmt::print(stderr, "warning: {}\n", m); };
  if (showProgress || trace)
    hooks.generation = [n = team.robotCount(), showProgress, trace](const GenerationReport& g, const TeamSolution&) {
      if (trace) trace->push_back(g);
      if (showProgress)
        fmt::print(stderr,
                   "[{:8.2f} s] generation {:>4}: best fitness {:.4f} (the fittest: assigned {}/{}, cost {:.10g}, {} "
                   "edges)\n",
                   g.elapsedSeconds, g.generation, g.bestFitness, g.assigned, n, g.cost, g.complexity);
    };
  return hooks;
}

}  // namespace sbcorla::cli
