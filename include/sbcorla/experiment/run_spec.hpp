#pragma once
/// @file run_spec.hpp
/// @brief One run of a study: what to generate, what to run on it and with which
/// parameters. Its key() is the run's identity in the study's CSV (resuming skips the runs
/// whose key is already there).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/generators/application.hpp"

namespace sbcorla {

/// @brief What a run does.
enum class RunKind : unsigned char {
  Solve,         ///< one registry solver on the generated team
  Learn,         ///< EL on the team, then harvesting of its best solution's chunks
  LearnThenEca,  ///< EL + harvesting into a fresh repository, then ECA/ERA on a test team
};
std::string_view runKindName(RunKind kind);
/// @brief "solve", "learn", "learn_then_eca"; nullopt otherwise.
std::optional<RunKind> parseRunKind(std::string_view text);

/// @brief The teacher of learn_then_eca runs, and of learn runs that name none: EL
/// (Algorithm 3), as in chapter 5.
inline constexpr std::string_view kStudyTeacher = "el";

/// @brief Which team ECA solves after learning (learn_then_eca).
enum class EcaTeam : unsigned char {
  Same,   ///< the team EL learned on (the dissertation's Figures 5.18-5.24)
  Other,  ///< an unseen team of the same application and size (seed + 1000)
};

/// @brief Everything that identifies one run.
struct RunSpec {
  RunKind kind = RunKind::Solve;
  std::string series;  ///< free label grouping runs for plots ("" when not given)
  Application app = Application::A;
  int robots = 5;
  std::uint64_t seed = 1;  ///< the team's seed, and the solver's unless params set one
  /// @brief The solver (solve), "el" (learn) or the online solver eca/era (learn_then_eca).
  std::string algorithm;
  /// @brief Parameters as given in the study (the solver's for solve, EL's otherwise);
  /// an object, keys sorted.
  nlohmann::json params = nlohmann::json::object();
  double timeLimit = 10;  ///< seconds, per solver call (learn_then_eca: EL's)
  /// @brief learn_then_eca: seconds for ECA/ERA (nullopt: timeLimit).
  std::optional<double> onlineTimeLimit;
  bool stopAtFirst = false;  ///< stop the solver at its first solution (time figures)
  bool trace = false;        ///< learn kinds: write EL's per-generation trace
  EcaTeam ecaTeam = EcaTeam::Same;

  /// @brief The canonical compact JSON of `params` ("{}" when empty).
  [[nodiscard]] std::string paramsText() const;
  /// @brief The options as one cell: "first", "trace", "other", "online=S" joined by ','
  /// ("" for none).
  [[nodiscard]] std::string optionsText() const;
  /// @brief The identity as the CSV's first cells: kind, series, app, robots, seed,
  /// algorithm, parameters, time limit, options (identityColumns() names them).
  [[nodiscard]] std::vector<std::string> identityCells() const;
  /// @brief identityCells() joined by '|': stable across runs and platforms.
  [[nodiscard]] std::string key() const;
  /// @brief A short human label ("solve ca A10 s3 {...}").
  [[nodiscard]] std::string label() const;
  /// @brief The seed of the team ECA solves (learn_then_eca).
  [[nodiscard]] std::uint64_t testSeed() const { return ecaTeam == EcaTeam::Same ? seed : seed + 1000; }
};

/// @brief The names of identityCells(), in order.
const std::vector<std::string>& identityColumns();
/// @brief The key of identity cells read back from a CSV row.
std::string joinKey(const std::vector<std::string>& identityCells);

/// @brief Every field of a run, for another process to run it (runSpecFromJson reads it back
/// exactly).
nlohmann::json toJson(const RunSpec& spec);
/// @brief A run from toJson's object; std::invalid_argument for anything else.
RunSpec runSpecFromJson(const nlohmann::json& json);

/// @brief The canonical text of a time limit in keys and CSV cells ("%.6g").
std::string formatSeconds(double seconds);

}  // namespace sbcorla
