#include "sbcorla/experiment/tune.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

namespace sbcorla {

namespace {

/// The teams of a round or of the test: every size × the first `seeds` seeds.
struct Team {
  int robots;
  std::uint64_t seed;
};
std::vector<Team> teamsOf(const TuneTeams& t, std::size_t seeds) {
  std::vector<Team> out;
  for (int n : t.robots)
    for (std::size_t s = 0; s < seeds && s < t.seeds.size(); ++s) out.push_back({n, t.seeds[s]});
  return out;
}

class Tuner {
 public:
  Tuner(const TuneSpec& spec, CsvLog& log, const RunnerOptions& options, const StudyExecutor& executor,
        const TuneHooks& hooks)
      : spec_(spec), log_(log), options_(options), executor_(executor), hooks_(hooks) {}

  TuneResult run() {
    result_.candidates = sampleCandidates(spec_);
    result_.schedule =
        halvingSchedule(static_cast<int>(result_.candidates.size()), spec_.eta, spec_.rounds, spec_.train.seeds.size());
    std::map<Application, std::vector<int>> alive;
    std::vector<TuneAppResult> apps;
    for (Application app : spec_.apps) {
      TuneAppResult a;
      a.app = app;
      apps.push_back(a);
      for (const TuneCandidate& c : result_.candidates) alive[app].push_back(c.id);
    }
    const std::size_t rounds = result_.schedule.size();
    for (std::size_t r = 0; r < rounds; ++r) {
      const std::vector<Team> teams = teamsOf(spec_.train, result_.schedule[r].seeds);
      Study study = named(fmt::format("round{}", r + 1));
      for (Application app : spec_.apps)
        for (int id : alive[app])
          for (const Team& t : teams) study.runs.push_back(trainingRun(app, id, t));
      if (!execute(fmt::format("round {}/{}", r + 1, rounds), study)) return result_;
      const auto outcomes = outcomesByKey(readCsv(log_.file()));
      for (TuneAppResult& a : apps) {
        std::vector<int>& ids = alive[a.app];
        std::vector<std::vector<RunOutcome>> table;
        for (int id : ids) {
          std::vector<RunOutcome> row;
          for (const Team& t : teams) row.push_back(lookup(outcomes, trainingRun(a.app, id, t)));
          table.push_back(std::move(row));
        }
        TuneRoundResult round;
        round.seeds = result_.schedule[r].seeds;
        round.scores = rankCandidates(ids, table);
        if (r == 0) a.importance = importance(round.scores);
        std::sort(round.scores.begin(), round.scores.end(), betterScore);
        if (r + 1 < rounds) {
          const auto keep = static_cast<std::size_t>(result_.schedule[r + 1].candidates);
          for (std::size_t i = 0; i < round.scores.size() && i < keep; ++i)
            round.kept.push_back(round.scores[i].candidate);
          // The defaults run every round, so that the last round compares the choice with
          // them on every training team: the tuned settings never rank below them there.
          if (std::find(round.kept.begin(), round.kept.end(), 0) == round.kept.end()) round.kept.push_back(0);
          std::sort(round.kept.begin(), round.kept.end());
          ids = round.kept;
        } else {
          a.best = round.scores.front().candidate;
          a.bestScore = round.scores.front();
          for (const CandidateScore& s : round.scores)
            if (s.candidate == 0) a.defaultScore = s;
          const auto row = [&](int id) {
            return table[static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin())];
          };
          std::vector<int> robots;
          for (const Team& t : teams) robots.push_back(t.robots);
          a.train = compareOutcomes(row(0), row(a.best), robots);
        }
        a.rounds.push_back(std::move(round));
      }
    }
    if (!spec_.test.seeds.empty() && !compare(apps)) return result_;
    result_.apps = std::move(apps);
    return result_;
  }

 private:
  Study named(const std::string& phase) const {
    Study s;
    s.name = spec_.name + "-" + phase;
    s.description = spec_.description;
    s.variant = spec_.variant;
    return s;
  }

  RunSpec trainingRun(Application app, int id, const Team& t) const {
    return tuneRun(kTuneSeries, app, t.robots, t.seed, result_.candidates[static_cast<std::size_t>(id)].params,
                   spec_.train.timeLimit);
  }

  /// Hands the runs not yet in the CSV to the executor; false when it was cancelled.
  bool execute(const std::string& label, const Study& study) {
    Study pending = study;
    pending.runs.clear();
    const CsvTable table = readCsv(log_.file());
    for (const RunSpec* r : pendingRuns(study, table.rows)) pending.runs.push_back(*r);
    if (hooks_.phaseStarted) hooks_.phaseStarted(label, pending, study.runs.size());
    StudySummary summary;
    if (!pending.runs.empty()) summary = executor_(pending, log_, options_);
    result_.runsDone += summary.progress.done;
    result_.invalid += summary.progress.invalid;
    if (hooks_.phaseFinished) hooks_.phaseFinished(label, summary);
    const bool cancelled = summary.cancelled || (options_.cancel && options_.cancel->load());
    result_.cancelled = cancelled;
    return !cancelled;
  }

  static RunOutcome lookup(const std::map<std::string, RunOutcome>& outcomes, const RunSpec& run) {
    const auto it = outcomes.find(run.key());
    if (it == outcomes.end())
      throw std::runtime_error("tune: the run '" + run.label() + "' is not in the CSV after its round");
    return it->second;
  }

  std::vector<ParamImportance> importance(const std::vector<CandidateScore>& scores) const {
    std::vector<nlohmann::json> params;
    std::vector<double> values;
    for (const CandidateScore& s : scores) {
      params.push_back(result_.candidates[static_cast<std::size_t>(s.candidate)].params);
      values.push_back(s.meanRank);
    }
    return parameterImportance(spec_.space, params, values);
  }

  /// The defaults and each application's best settings on the unseen test teams.
  bool compare(std::vector<TuneAppResult>& apps) {
    const std::vector<Team> teams = teamsOf(spec_.test, spec_.test.seeds.size());
    const auto run = [&](const TuneAppResult& a, bool tuned, const Team& t) {
      return tuneRun(tuned ? kTestTunedSeries : kTestDefaultSeries, a.app, t.robots, t.seed,
                     result_.candidates[static_cast<std::size_t>(tuned ? a.best : 0)].params, spec_.test.timeLimit);
    };
    Study study = named("test");
    for (const TuneAppResult& a : apps)
      for (bool tuned : {false, true})
        for (const Team& t : teams) study.runs.push_back(run(a, tuned, t));
    if (!execute("test", study)) return false;
    const auto outcomes = outcomesByKey(readCsv(log_.file()));
    for (TuneAppResult& a : apps) {
      std::vector<RunOutcome> d, u;
      std::vector<int> robots;
      for (const Team& t : teams) {
        d.push_back(lookup(outcomes, run(a, false, t)));
        u.push_back(lookup(outcomes, run(a, true, t)));
        robots.push_back(t.robots);
      }
      a.test = compareOutcomes(d, u, robots);
    }
    return true;
  }

  const TuneSpec& spec_;
  CsvLog& log_;
  const RunnerOptions& options_;
  const StudyExecutor& executor_;
  const TuneHooks& hooks_;
  TuneResult result_;
};

}  // namespace

TuneResult tune(const TuneSpec& spec, CsvLog& log, const RunnerOptions& options, const StudyExecutor& executor,
                const TuneHooks& hooks) {
  return Tuner(spec, log, options, executor, hooks).run();
}

}  // namespace sbcorla
