#include "sbcorla/experiment/tune_spec.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/evolve/el_params.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/io/yaml_fields.hpp"
#include "yaml_json.hpp"

namespace sbcorla {

std::vector<ParamDomain> defaultTuneSpace() {
  const auto range = [](std::string key, double low, double high, bool integer = false, bool log = false) {
    ParamDomain d;
    d.key = std::move(key);
    d.low = low;
    d.high = high;
    d.integer = integer;
    d.log = log;
    return d;
  };
  ParamDomain selection;
  selection.key = "fitness_proportionate";
  selection.kind = ParamDomain::Kind::Choice;
  selection.choices = {true, false};
  // Within the table's valid ranges; the population is searched in log space because its
  // effect (and its cost per generation) is multiplicative. Rates of 0 are left out where
  // they switch an operator off entirely: that is a different algorithm, not a tuning.
  return {range("population", 50, 1000, true, true),
          range("connect_rate", 0.1, 1),
          range("cs_connect_rate", 0.1, 1),
          range("crossover_rate", 0.1, 1),
          range("mutation_rate", 0.001, 0.2, false, true),
          selection,
          range("tournament_rate", 0.5, 1),
          range("weight_cost", 0, 1),
          range("weight_complexity", 0, 1),
          range("weight_robots", 0.1, 1)};
}

namespace {

using detail::scalarJson;
using detail::YamlFields;

/// The type of an EL parameter as its table documents it ("integer", "number", "boolean").
std::string paramType(const std::string& key) {
  for (const ParamInfo& p : elParamTable().info())
    if (p.key == key) return p.type;
  return "";
}

class TuneParser {
 public:
  explicit TuneParser(std::string source) : y_(std::move(source)) {}

  TuneSpec parse(const std::string& text, const std::string& variant) {
    const YAML::Node root = y_.load(text);
    if (root.IsMap() && YamlFields::get(root, "study").IsDefined() && !YamlFields::get(root, "tune").IsDefined())
      y_.fail(YamlFields::get(root, "study"),
              "this is a study (key 'study'): run it with `sbcorla experiment --study`; a tune file "
              "starts with 'tune:' (docs/tuning.md)");
    y_.checkMap(root, "tune file", {"tune", "description", "quick", "full"});
    TuneSpec s;
    s.variant = variant;
    const YAML::Node name = YamlFields::get(root, "tune");
    s.name = YamlFields::present(name) ? y_.name(name, "tune") : std::filesystem::path(y_.source()).stem().string();
    if (const YAML::Node d = YamlFields::get(root, "description"); YamlFields::present(d))
      s.description = y_.scalar(d, "description");
    if (variant != "quick" && variant != "full")
      throw InputError(y_.source(), 0, 0, "variant must be quick or full, got '" + variant + "'");
    const YAML::Node v = YamlFields::get(root, variant);
    if (!YamlFields::present(v)) y_.fail(root, "the tune file has no '" + variant + "' variant");
    readVariant(v, s);
    return s;
  }

 private:
  void readVariant(const YAML::Node& node, TuneSpec& s) {
    y_.checkMap(node, "variant",
                {"apps", "robots", "seeds", "time_limit", "test", "search", "params", "candidates", "eta", "rounds",
                 "tune_seed"});
    for (const YAML::Node& a : required(node, "apps")) {
      const auto app = parseApplication(y_.scalar(a, "apps"));
      if (!app) y_.fail(a, "apps: '" + a.Scalar() + "' is not an application (A, B, C or D)");
      if (std::find(s.apps.begin(), s.apps.end(), *app) != s.apps.end())
        y_.fail(a, "apps: '" + a.Scalar() + "' is listed twice");
      s.apps.push_back(*app);
    }
    s.train = readTeams(node, s.apps, "", true);
    if (const YAML::Node t = YamlFields::get(node, "test"); YamlFields::present(t)) {
      y_.checkMap(t, "test", {"robots", "seeds", "time_limit"});
      s.test = readTeams(t, s.apps, "test: ", false);
      if (!YamlFields::present(YamlFields::get(t, "time_limit"))) s.test.timeLimit = s.train.timeLimit;
      const auto seeds = y_.sequence(YamlFields::get(t, "seeds"), "test: seeds");
      for (std::size_t i = 0; i < s.test.seeds.size(); ++i)
        if (std::find(s.train.seeds.begin(), s.train.seeds.end(), s.test.seeds[i]) != s.train.seeds.end())
          y_.fail(seeds[i], fmt::format("test: seed {} is a training seed; the test teams must be ones the tuning "
                                        "never saw",
                                        s.test.seeds[i]));
    }
    s.candidates = static_cast<int>(bounded(node, "candidates", 2, 10000, s.candidates));
    s.eta = static_cast<int>(bounded(node, "eta", 2, 100, s.eta));
    s.rounds = static_cast<int>(bounded(node, "rounds", 1, 20, s.rounds));
    s.tuneSeed = static_cast<std::uint64_t>(bounded(node, "tune_seed", 0, (1LL << 62), 1));
    readFixed(node, s);
    if (const YAML::Node sp = YamlFields::get(node, "search"); YamlFields::present(sp)) {
      y_.checkOpenMap(sp, "search");
      for (auto it = sp.begin(); it != sp.end(); ++it) s.space.push_back(readDomain(it->first, it->second, s.fixed));
      if (s.space.empty()) y_.fail(sp, "search must list at least one parameter");
    } else {
      s.space = defaultTuneSpace();
      for (const ParamDomain& d : s.space)
        if (s.fixed.contains(d.key))
          y_.fail(YamlFields::get(node, "params"),
                  "params: '" + d.key +
                      "' is searched by the default space; list the parameters to search under "
                      "'search' to fix it");
    }
  }

  TuneTeams readTeams(const YAML::Node& node, const std::vector<Application>& apps, const std::string& prefix,
                      bool requireSeeds) {
    TuneTeams t;
    for (const YAML::Node& r : required(node, "robots", prefix)) {
      const long long n = y_.integer(r, prefix + "robots");
      if (n < 1 || n > 100000) y_.fail(r, fmt::format("{}robots must be between 1 and 100000, got {}", prefix, n));
      for (Application app : apps) try {
          (void)generateApplication(app, static_cast<int>(n), 1);
        } catch (const std::invalid_argument& e) {
          y_.fail(r, fmt::format("{}robots: {}", prefix, e.what()));
        }
      t.robots.push_back(static_cast<int>(n));
    }
    std::set<std::uint64_t> seen;
    const YAML::Node seeds = YamlFields::get(node, "seeds");
    if (requireSeeds || YamlFields::present(seeds))
      for (const YAML::Node& sd : required(node, "seeds", prefix)) {
        const long long n = y_.integer(sd, prefix + "seeds");
        if (n < 0) y_.fail(sd, fmt::format("{}seeds must be non-negative, got {}", prefix, n));
        if (!seen.insert(static_cast<std::uint64_t>(n)).second)
          y_.fail(sd, fmt::format("{}seeds: {} is listed twice", prefix, n));
        t.seeds.push_back(static_cast<std::uint64_t>(n));
      }
    if (const YAML::Node tl = YamlFields::get(node, "time_limit"); YamlFields::present(tl)) {
      t.timeLimit = y_.number(tl, prefix + "time_limit");
      if (!(t.timeLimit > 0) || t.timeLimit > 1e6)
        y_.fail(tl, fmt::format("{}time_limit must be > 0 seconds, got {}", prefix, tl.Scalar()));
    }
    return t;
  }

  std::vector<YAML::Node> required(const YAML::Node& node, const char* key, const std::string& prefix = "") {
    const YAML::Node v = YamlFields::get(node, key);
    if (!YamlFields::present(v)) y_.fail(node, prefix + "'" + key + "' is required");
    auto list = y_.sequence(v, prefix + key);
    if (list.empty()) y_.fail(v, prefix + key + " must list at least one value");
    return list;
  }

  long long bounded(const YAML::Node& node, const char* key, long long low, long long high, long long fallback) {
    const YAML::Node v = YamlFields::get(node, key);
    if (!YamlFields::present(v)) return fallback;
    const long long n = y_.integer(v, key);
    if (n < low || n > high) y_.fail(v, fmt::format("{} must be between {} and {}, got {}", key, low, high, n));
    return n;
  }

  /// Fixed parameters: EL's own (checked on the table), neither the seed (the team's) nor
  /// the threads (the runner's: one per run).
  void readFixed(const YAML::Node& node, TuneSpec& s) {
    const YAML::Node p = YamlFields::get(node, "params");
    if (!YamlFields::present(p)) return;
    y_.checkOpenMap(p, "params");
    for (auto it = p.begin(); it != p.end(); ++it) {
      const std::string k = it->first.Scalar();
      checkKey(it->first, k, "params");
      s.fixed[k] = scalarJson(y_, it->second, "params: " + k);
    }
    try {
      (void)elParamsFromJson(s.fixed);
    } catch (const std::invalid_argument& e) {
      y_.fail(p, std::string("params: ") + e.what());
    }
  }

  void checkKey(const YAML::Node& at, const std::string& k, const std::string& where) {
    if (!elParamTable().has(k)) {
      std::string known;
      for (std::string_view n : elParamNames()) known += (known.empty() ? "" : ", ") + std::string(n);
      y_.fail(at, fmt::format("{}: '{}' is not a parameter of EL (it has: {})", where, k, known));
    }
    if (k == "seed") y_.fail(at, where + ": seed is the team's (every candidate runs with each team's seed)");
    if (k == "threads") y_.fail(at, where + ": threads is set by the runner (1 per run)");
  }

  /// One value of `key` on EL's table, with the other fixed parameters; its message at `at`.
  void checkValue(const YAML::Node& at, const std::string& key, const nlohmann::json& value,
                  const nlohmann::json& fixed) {
    nlohmann::json p = fixed;
    p[key] = value;
    try {
      (void)elParamsFromJson(p);
    } catch (const std::invalid_argument& e) {
      y_.fail(at, std::string("search: ") + key + ": " + e.what());
    }
  }

  ParamDomain readDomain(const YAML::Node& keyNode, const YAML::Node& value, const nlohmann::json& fixed) {
    ParamDomain d;
    d.key = keyNode.Scalar();
    checkKey(keyNode, d.key, "search");
    if (fixed.contains(d.key)) y_.fail(keyNode, "search: '" + d.key + "' is also fixed under params");
    const std::string type = paramType(d.key);
    if (value.IsSequence()) {
      d.kind = ParamDomain::Kind::Choice;
      std::set<std::string> seen;
      for (const YAML::Node& c : y_.sequence(value, "search: " + d.key)) {
        nlohmann::json v = scalarJson(y_, c, "search: " + d.key);
        checkValue(c, d.key, v, fixed);
        if (!seen.insert(v.dump()).second) y_.fail(c, "search: " + d.key + ": " + v.dump() + " is listed twice");
        d.choices.push_back(std::move(v));
      }
      if (d.choices.size() < 2) y_.fail(value, "search: " + d.key + " must list at least two values to choose from");
      return d;
    }
    if (type != "integer" && type != "number")
      y_.fail(value,
              fmt::format("search: {} is a {}: list its values ([true, false]) instead of a range", d.key, type));
    y_.checkMap(value, "search: " + d.key, {"min", "max", "log"});
    const YAML::Node lo = YamlFields::get(value, "min"), hi = YamlFields::get(value, "max");
    if (!YamlFields::present(lo) || !YamlFields::present(hi))
      y_.fail(value, "search: " + d.key + " needs min and max (or a list of values)");
    d.integer = type == "integer";
    d.low = d.integer ? static_cast<double>(y_.integer(lo, "min")) : y_.number(lo, "min");
    d.high = d.integer ? static_cast<double>(y_.integer(hi, "max")) : y_.number(hi, "max");
    const auto json = [&](double v) {
      return d.integer ? nlohmann::json(static_cast<long long>(v)) : nlohmann::json(v);
    };
    checkValue(lo, d.key, json(d.low), fixed);
    checkValue(hi, d.key, json(d.high), fixed);
    if (!(d.low < d.high))
      y_.fail(value, fmt::format("search: {}: min ({}) must be below max ({})", d.key, lo.Scalar(), hi.Scalar()));
    if (const YAML::Node l = YamlFields::get(value, "log"); YamlFields::present(l)) {
      const std::string t = y_.scalar(l, "log");
      if (t != "true" && t != "false") y_.fail(l, "search: " + d.key + ": log must be true or false, got '" + t + "'");
      d.log = t == "true";
      if (d.log && d.low <= 0) y_.fail(l, "search: " + d.key + ": log needs min > 0, got " + lo.Scalar());
    }
    return d;
  }

  YamlFields y_;
};

}  // namespace

TuneSpec parseTuneSpec(const std::string& text, const std::string& source, const std::string& variant) {
  return TuneParser(source).parse(text, variant);
}

TuneSpec loadTuneSpec(const std::filesystem::path& file, const std::string& variant) {
  return parseTuneSpec(readInputText(file), file.string(), variant);
}

}  // namespace sbcorla
