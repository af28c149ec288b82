#pragma once
/// @file tune_plan.hpp
/// @brief What `sbcorla tune` will run, before anything runs: the successive-halving
/// schedule (candidates and training seeds per round), the candidates (a function of the
/// tune seed alone, Table A.3's defaults first) and the runs of one candidate on one team.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sbcorla/experiment/run_spec.hpp"
#include "sbcorla/experiment/tune_spec.hpp"

namespace sbcorla {

/// @brief One round of successive halving.
struct TuneRound {
  int candidates = 0;     ///< candidates ranked in the round (not counting the carried defaults)
  std::size_t seeds = 0;  ///< training seeds the round runs them on (the first ones), every size
};

/// @brief The schedule: round 0 ranks all `candidates` on the fewest seeds; each next round
/// keeps the best ceil(n / eta) and runs them on eta times the seeds, the last round on all
/// `seeds` (round r on ceil(seeds / eta^(R-1-r)) seeds). `rounds` 0: as many as it takes to
/// leave at most eta candidates in the last round (at least one round). E.g. 8 candidates,
/// eta 2, 4 seeds: (8, 1), (4, 2), (2, 4).
std::vector<TuneRound> halvingSchedule(int candidates, int eta, int rounds, std::size_t seeds);
/// @brief The schedule of a tune file.
std::vector<TuneRound> halvingSchedule(const TuneSpec& spec);

/// @brief One setting of EL's parameters in the search.
struct TuneCandidate {
  int id = 0;                                        ///< 0: Table A.3's defaults
  nlohmann::json params = nlohmann::json::object();  ///< the fixed and the sampled keys (no threads, no seed)
};

/// @brief The candidates, the same for every application: id 0 is Table A.3's defaults (with
/// the fixed parameters), ids 1.. are drawn from the search space by a generator seeded with
/// the tune seed and the id (numbers rounded to 3 significant digits, integers to integers),
/// redrawn when EL's table rejects the combination or an earlier candidate has the same
/// settings (after 100 draws it is left out, so a small space may give fewer candidates).
std::vector<TuneCandidate> sampleCandidates(const TuneSpec& spec);

/// @brief The series of the training runs; of the test runs with the defaults and with the
/// tuned settings (also the series of the generated tuned-vs-default study).
inline constexpr std::string_view kTuneSeries = "tune";
inline constexpr std::string_view kTestDefaultSeries = "test-default";
inline constexpr std::string_view kTestTunedSeries = "test-tuned";

/// @brief EL (a solve run of the registry's "el") with `params` and one evaluation thread, as
/// every run of a study, on the team (app, robots, seed) under `timeLimit`.
RunSpec tuneRun(std::string_view series, Application app, int robots, std::uint64_t seed, const nlohmann::json& params,
                double timeLimit);

}  // namespace sbcorla
