#pragma once
/// @file scenario.hpp
/// @brief The simulator of an online session (issue 19, item 4): a team and a task, the
/// true success probabilities where they differ from the declared ones (hidden from the
/// planner), a schedule of events by episode, the number of episodes and a seed. Each
/// episode the session's plan is executed (every instance of a served robot's goal
/// closure succeeds with its true probability), the outcomes are fed back, then the
/// episode's scheduled events are applied. docs/online_simulation.md describes the file.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sbcorla/model/task.hpp"
#include "sbcorla/online/accommodation.hpp"
#include "sbcorla/online/online_event.hpp"
#include "sbcorla/search/termination.hpp"

namespace sbcorla {

/// @brief A true success probability: of `schema` on `robot`, else on every robot of
/// robot type `type` (the declared type: its label, or its canonical sensor string), else
/// on every robot.
struct TrueSuccess {
  std::string schema;
  std::string type;   ///< "" when not restricted to a type
  std::string robot;  ///< "" when not restricted to a robot
  double success = 1;
};

/// @brief An event scheduled after the execution of episode `episode` (1-based).
struct ScheduledEvent {
  int episode = 1;
  OnlineEvent event;
};

/// @brief A simulation scenario.
struct Scenario {
  std::string name;  ///< the file's stem, or "scenario"
  Problem problem;   ///< the team and task (min_success override applied)
  std::vector<TrueSuccess> truth;
  std::vector<ScheduledEvent> events;  ///< in episode order (stable)
  int episodes = 50;
  std::uint64_t seed = 1;
  double improveSeconds = 0;  ///< > 0: improve() for this long after each episode's events
  /// Accommodation's prior strength, forgetting and optimism (keys `prior_strength`,
  /// `forgetting`, `optimism`); `enabled` is set by the simulation mode.
  AccommodationParams accommodation;
  /// Time limit of a repair. A repair is one CA ordering; the generous default lets it finish
  /// on a loaded machine too, so that the rows do not depend on the machine's speed.
  double repairSeconds = 60;

  /// @brief The true success probability of `schema` on a robot with id `robot` and
  /// declared type `type` (the most specific entry; the declared success without one).
  [[nodiscard]] double trueSuccess(const Schema& schema, std::string_view robot, std::string_view type) const;
};

/// @brief Called with each file a scenario names (its key, `team` or `task`, and the path
/// resolved against the scenario's folder) before that file is read; it may throw (e.g. an
/// InputError for a file over a size limit, or one that a command also writes) to refuse it.
using ScenarioFileCheck = std::function<void(std::string_view key, const std::filesystem::path& path)>;

/// @brief Reads a scenario file. Keys: `team` (a team file, or a combined team + task
/// file) and `task`, or `generate: {app, robots, seed}`; `min_success`, `episodes`,
/// `seed`, `improve_seconds`, `repair_seconds`, `prior_strength`, `truth` (list of {schema, type | robot, success}) and
/// `events` (list of {episode, event, ...} with the fields of the online events). Paths
/// are relative to the scenario file's folder; `check` (when given) sees each before it is
/// read. Throws InputError naming the file and the line of every bad field, and naming any
/// file that is not a regular file.
Scenario readScenario(const std::filesystem::path& path, const ScenarioFileCheck& check = {});
/// @brief The same from text; `source` names the file, `base` resolves relative paths.
Scenario parseScenarioText(const std::string& text, const std::string& source, const std::filesystem::path& base,
                           const ScenarioFileCheck& check = {});

/// @brief How the planner of a simulation learns: from the outcomes (accommodation), not
/// at all (declared success only), or not at all because it knows the truth (oracle).
enum class SimulationMode : std::uint8_t { Accommodation, None, Oracle };
std::string_view modeName(SimulationMode mode);
std::optional<SimulationMode> parseMode(std::string_view name);

/// @brief One episode of a simulation.
struct EpisodeRow {
  SimulationMode mode = SimulationMode::Accommodation;
  int episode = 0;
  std::size_t robots = 0;             ///< robots in the team
  std::size_t served = 0;             ///< robots the plan serves (as the planner believes)
  std::size_t missionsSucceeded = 0;  ///< served robots whose whole closure succeeded
  double successRate = 0;             ///< missionsSucceeded / robots
  double planCost = 0;
  double replanLatencyMs = 0;     ///< the replans since the previous episode's plan, summed
  std::size_t robotsChanged = 0;  ///< robots whose flow changed since the previous episode
  std::uint64_t planVersion = 0;
};

/// @brief Runs `episodes` episodes (the scenario's when 0) in `mode`. Deterministic for a
/// scenario except for the latencies (and with improve_seconds > 0, which is timed). Every
/// instance's draw depends only on (seed, episode, robot, schema, role, partner), so every
/// mode sees the same draw for the same instance. `termination` (its time limit or
/// cancellation) is checked before each episode and ends an episode's improvement: the
/// rows of the episodes done so far are returned, fewer than `episodes` when it stopped the
/// run. Throws std::invalid_argument when a scheduled event does not fit the team (naming
/// the episode).
std::vector<EpisodeRow> simulate(const Scenario& scenario, SimulationMode mode, int episodes = 0,
                                 const Termination& termination = {});

}  // namespace sbcorla
