#pragma once
/// @file tune_spec.hpp
/// @brief A tune file: which of EL's parameters (Table A.3) `sbcorla tune` searches, over
/// which ranges, on which training teams of which applications, with which successive-halving
/// schedule, and the unseen test teams the tuned settings are compared on against the
/// defaults. Variants `quick` and `full` as in a study; every mistake is an InputError naming
/// the file, the line and the key (docs/tuning.md has the format).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/generators/application.hpp"

namespace sbcorla {

/// @brief The values one parameter may take in the search.
struct ParamDomain {
  enum class Kind : unsigned char {
    Range,  ///< numbers in [low, high] (integers when the parameter is one)
    Choice  ///< one of `choices`
  };
  std::string key;  ///< an elParamNames() key
  Kind kind = Kind::Range;
  bool integer = false;  ///< Range: the parameter is an integer (values rounded)
  bool log = false;      ///< Range: sampled uniformly in log space (low > 0)
  double low = 0, high = 0;
  std::vector<nlohmann::json> choices;  ///< Choice: the values, as JSON
};

/// @brief The default search space: the continuous, integer and selection parameters of
/// Table A.3 that shape EL's search (population, κ, ρ, γ, δ, selection mode, tournament rate,
/// the cost, complexity and robots weights), each over a range within its valid one.
std::vector<ParamDomain> defaultTuneSpace();

/// @brief Teams of one application: every size × every seed.
struct TuneTeams {
  std::vector<int> robots;
  std::vector<std::uint64_t> seeds;
  double timeLimit = 5;  ///< seconds per EL run
};

/// @brief One variant of a tune file.
struct TuneSpec {
  std::string name;         ///< `tune:` (default: the file's stem)
  std::string description;  ///< `description:`
  std::string variant;      ///< the variant read
  std::vector<Application> apps;
  /// @brief The training teams. Round r of the halving uses the first seedsInRound(r) seeds
  /// (every size), the last round all of them.
  TuneTeams train;
  /// @brief Unseen teams (seeds disjoint from the training ones) on which the best settings
  /// of each application are compared with the defaults; no seeds: no comparison.
  TuneTeams test;
  std::vector<ParamDomain> space;                   ///< `search:` (default: defaultTuneSpace())
  nlohmann::json fixed = nlohmann::json::object();  ///< `params:`: set for every candidate, the defaults too
  int candidates = 8;          ///< initial candidates per application, Table A.3's defaults among them
  int eta = 2;                 ///< halving factor: each round keeps ceil(n / eta) of its n candidates
  int rounds = 0;              ///< 0: until at most eta candidates remain (see halvingSchedule)
  std::uint64_t tuneSeed = 1;  ///< the candidates are a function of it alone
};

/// @brief Parses a tune file's text and reads `variant`. `source` names it in errors.
/// Parameters and ranges are checked against EL's parameter table (elParamTable()).
TuneSpec parseTuneSpec(const std::string& text, const std::string& source, const std::string& variant);
/// @brief Reads and parses a tune file.
TuneSpec loadTuneSpec(const std::filesystem::path& file, const std::string& variant);

}  // namespace sbcorla
