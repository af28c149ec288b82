#include "sbcorla/experiment/run_spec.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

std::string_view runKindName(RunKind kind) {
  switch (kind) {
    case RunKind::Solve: return "solve";
    case RunKind::Learn: return "learn";
    case RunKind::LearnThenEca: return "learn_then_eca";
  }
  return "?";
}

std::optional<RunKind> parseRunKind(std::string_view text) {
  for (RunKind k : {RunKind::Solve, RunKind::Learn, RunKind::LearnThenEca})
    if (runKindName(k) == text) return k;
  return std::nullopt;
}

std::string formatSeconds(double seconds) { return fmt::format("{:.6g}", seconds); }

std::string RunSpec::paramsText() const { return params.is_object() ? params.dump() : std::string("{}"); }

std::string RunSpec::optionsText() const {
  std::string options;
  const auto add = [&](const char* o) {
    if (!options.empty()) options += ',';
    options += o;
  };
  if (stopAtFirst) add("first");
  if (trace) add("trace");
  if (kind == RunKind::LearnThenEca && ecaTeam == EcaTeam::Other) add("other");
  if (kind == RunKind::LearnThenEca && onlineTimeLimit) add(("online=" + formatSeconds(*onlineTimeLimit)).c_str());
  return options;
}

std::vector<std::string> RunSpec::identityCells() const {
  return {std::string(runKindName(kind)),
          series,
          std::string(applicationInfo(app).letter),
          std::to_string(robots),
          std::to_string(seed),
          algorithm,
          paramsText(),
          formatSeconds(timeLimit),
          optionsText()};
}

const std::vector<std::string>& identityColumns() {
  static const std::vector<std::string> names{"kind",      "series", "app",        "robots", "seed",
                                              "algorithm", "params", "time_limit", "options"};
  return names;
}

std::string joinKey(const std::vector<std::string>& cells) {
  std::string key;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) key += '|';
    key += cells[i];
  }
  return key;
}

std::string RunSpec::key() const { return joinKey(identityCells()); }

nlohmann::json toJson(const RunSpec& spec) {
  nlohmann::json j{{"kind", runKindName(spec.kind)},
                   {"series", spec.series},
                   {"app", applicationInfo(spec.app).letter},
                   {"robots", spec.robots},
                   {"seed", spec.seed},
                   {"algorithm", spec.algorithm},
                   {"params", spec.params},
                   {"time_limit", spec.timeLimit},
                   {"stop_at_first", spec.stopAtFirst},
                   {"trace", spec.trace},
                   {"eca_team", spec.ecaTeam == EcaTeam::Same ? "same" : "other"}};
  if (spec.onlineTimeLimit) j["online_time_limit"] = *spec.onlineTimeLimit;
  return j;
}

RunSpec runSpecFromJson(const nlohmann::json& j) {
  try {
    RunSpec spec;
    const auto kind = parseRunKind(j.at("kind").get<std::string>());
    const auto app = parseApplication(j.at("app").get<std::string>());
    if (!kind || !app) throw std::invalid_argument("unknown kind or application");
    spec.kind = *kind;
    spec.app = *app;
    spec.series = j.at("series").get<std::string>();
    spec.robots = j.at("robots").get<int>();
    spec.seed = j.at("seed").get<std::uint64_t>();
    spec.algorithm = j.at("algorithm").get<std::string>();
    spec.params = j.at("params");
    spec.timeLimit = j.at("time_limit").get<double>();
    spec.stopAtFirst = j.at("stop_at_first").get<bool>();
    spec.trace = j.at("trace").get<bool>();
    spec.ecaTeam = j.at("eca_team").get<std::string>() == "other" ? EcaTeam::Other : EcaTeam::Same;
    if (j.contains("online_time_limit")) spec.onlineTimeLimit = j.at("online_time_limit").get<double>();
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not a run: ") + e.what());
  }
}

std::string RunSpec::label() const {
  std::string s =
      fmt::format("{} {} {}{} s{}", runKindName(kind), algorithm, applicationInfo(app).letter, robots, seed);
  if (!series.empty()) s += fmt::format(" [{}]", series);
  if (!params.empty()) s += fmt::format(" {}", paramsText());
  return s;
}

}  // namespace sbcorla
