// sbcorla simulate: run a scenario's episodes with accommodation, without it and with an
// oracle; one CSV row per episode and mode (docs/online_simulation.md).

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "file_plan.hpp"
#include "interrupt.hpp"
#include "sbcorla/io/input_error.hpp"
#include "sbcorla/online/scenario.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla::cli {

namespace {

struct SimulateOptions {
  std::string scenario, out, modes = "accommodation,none,oracle";
  std::optional<int> episodes;
  std::optional<std::uint64_t> seed;
};

std::vector<SimulationMode> parseModes(const std::string& text) {
  std::vector<SimulationMode> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto m = parseMode(item);
    if (!m) throw InputError("--modes", 0, 0, "unknown mode '" + item + "' (accommodation, none, oracle)");
    if (std::find(out.begin(), out.end(), *m) == out.end()) out.push_back(*m);
  }
  if (out.empty()) throw InputError("--modes", 0, 0, "give at least one mode (accommodation, none, oracle)");
  return out;
}

/// Mean success rate of the last `n` rows (all when fewer).
double tailMean(const std::vector<EpisodeRow>& rows, std::size_t n) {
  if (rows.empty()) return 0;
  const std::size_t k = std::min(n, rows.size());
  double sum = 0;
  for (std::size_t i = rows.size() - k; i < rows.size(); ++i) sum += rows[i].successRate;
  return sum / static_cast<double>(k);
}

double headMean(const std::vector<EpisodeRow>& rows, std::size_t n) {
  if (rows.empty()) return 0;
  const std::size_t k = std::min(n, rows.size());
  double sum = 0;
  for (std::size_t i = 0; i < k; ++i) sum += rows[i].successRate;
  return sum / static_cast<double>(k);
}

std::string csv(const std::vector<std::vector<EpisodeRow>>& all) {
  std::string out =
      "mode,episode,robots,served,missions_succeeded,success_rate,plan_cost,replan_latency_ms,robots_changed,"
      "plan_version\n";
  for (const auto& rows : all)
    for (const auto& r : rows)
      out += fmt::format("{},{},{},{},{},{:.4f},{:.4f},{:.3f},{},{}\n", modeName(r.mode), r.episode, r.robots, r.served,
                         r.missionsSucceeded, r.successRate, r.planCost, r.replanLatencyMs, r.robotsChanged,
                         r.planVersion);
  return out;
}

int runSimulate(const SimulateOptions& o) {
  const auto modes = parseModes(o.modes);
  // Every file is checked before any work, the files the scenario names (as inputs, which
  // --out may not name either) before they are read.
  FilePlan files;
  files.input("--scenario", o.scenario).output("--out", o.out);
  const std::string of = std::filesystem::path(o.scenario).filename().string();
  Scenario scenario = readScenario(o.scenario, [&](std::string_view key, const std::filesystem::path& path) {
    files.input(fmt::format("{} of {}", key, of), path.string());
  });
  if (o.seed) scenario.seed = *o.seed;
  const int episodes = o.episodes.value_or(scenario.episodes);
  std::vector<std::vector<EpisodeRow>> all;
  const StopOnSignal signals;
  Termination stop;
  stop.cancelOn(signals.flag());
  for (auto m : modes) {
    try {
      all.push_back(simulate(scenario, m, episodes, stop));
    } catch (const std::invalid_argument& e) {
      throw InputError(o.scenario, 0, 0, e.what());
    }
    if (stop.cancelled()) break;
  }
  const bool interrupted = stop.cancelled();
  if (!o.out.empty()) writeFileAtomically(o.out, csv(all));
  constexpr std::size_t kWindow = 10;
  std::optional<double> acc, oracle;
  for (const auto& rows : all) {
    const double start = headMean(rows, 5), end = tailMean(rows, kWindow);
    if (rows.empty()) continue;
    if (rows.front().mode == SimulationMode::Accommodation) acc = end;
    if (rows.front().mode == SimulationMode::Oracle) oracle = end;
    fmt::print("{}: {:<13} success rate {:.3f} in the first {} episodes, {:.3f} in the last {}\n", scenario.name,
               modeName(rows.front().mode), start, std::min<std::size_t>(5, rows.size()), end,
               std::min(kWindow, rows.size()));
  }
  if (acc && oracle && !interrupted)
    fmt::print("{}: accommodation / oracle over the last {} episodes: {:.3f}\n", scenario.name, kWindow,
               *oracle > 0 ? *acc / *oracle : 0.0);
  if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  if (interrupted) {
    std::size_t total = 0;
    std::vector<std::string> done;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const std::size_t n = i < all.size() ? all[i].size() : 0;
      total += n;
      done.push_back(fmt::format("{} {}", modeName(modes[i]), n));
    }
    fmt::print(stderr, "interrupted: {} episodes done ({} of {} each){}\n", total, fmt::join(done, ", "), episodes,
               o.out.empty() ? "" : ", their rows written to " + o.out);
  }
  return kOk;
}

}  // namespace

Command addSimulateCommand(CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* app = root.add_subcommand(
      "simulate", "Simulate an online session: plan, execute with the true success probabilities, learn, repeat.");
  app->add_option("--scenario", o->scenario, "Scenario file (YAML): team, task, truth, events, episodes, seed")
      ->required();
  app->add_option("--out", o->out, "CSV file: one row per mode and episode (written atomically)");
  app->add_option("--modes", o->modes, "Comma-separated: accommodation, none, oracle")->capture_default_str();
  app->add_option("--episodes", o->episodes, "Episodes to run (default: the scenario's)")
      ->check(CLI::Range(1, 1000000));
  app->add_option("--seed", o->seed,
                  "Seed of the draws (default: the scenario's); the team stays as the scenario says");
  app->footer(
      "Each episode the session's plan is executed: every instance of a served robot's goal closure succeeds\n"
      "with its true probability (the scenario's 'truth', else the declared success); a mission succeeds when\n"
      "every instance of the robot's closure does, and fails for a robot the plan does not serve. The outcomes\n"
      "are fed back to the session, then the episode's scheduled events are applied.\n"
      "Modes: accommodation learns from the outcomes; none plans with the declared success; oracle plans\n"
      "with the true probabilities. Every mode sees the same draw for the same instance.\n"
      "CSV columns: mode, episode, robots, served, missions_succeeded, success_rate (missions / robots),\n"
      "plan_cost, replan_latency_ms, robots_changed (since the previous episode), plan_version.\n"
      "Prints per mode the mean success rate of the first 5 and the last 10 episodes, and accommodation / oracle.\n"
      "Plot the CSV with scripts/plot_simulation.py CSV PNG (scripts/simulation.sh runs the shipped scenarios).\n"
      "Files are checked before any episode: the scenario and the team and task files it names are inputs\n"
      "(regular files within --max-input-mb), which --out may not name. Ctrl-C or SIGTERM stops before the\n"
      "next episode and writes the rows of the episodes done so far (exit 0); a second one exits at once.");
  return {app, [o] { return runSimulate(*o); }};
}

}  // namespace sbcorla::cli
