#include "sbcorla/experiment/run_spec.hpp"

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

std::string RunSpec::label() const {
  std::string s =
      fmt::format("{} {} {}{} s{}", runKindName(kind), algorithm, applicationInfo(app).letter, robots, seed);
  if (!series.empty()) s += fmt::format(" [{}]", series);
  if (!params.empty()) s += fmt::format(" {}", paramsText());
  return s;
}

}  // namespace sbcorla
