#include "sbcorla/cluster/distributed_study.hpp"

#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace sbcorla {

namespace {

// The messages between rank 0 and the others; their bytes are JSON objects.
enum Tag : int {
  kWork = 1,    // 0 -> rank: {seq, spec, trace_dir, scratch_dir}
  kCancel = 2,  // 0 -> rank: {seq}: abandon that run
  kStop = 3,    // 0 -> rank: serve no more
  kResult = 4,  // rank -> 0: {seq, cells, valid, abandoned}
};

/// Sleeps between polls: short while messages come, up to a millisecond when none do.
class Backoff {
 public:
  void reset() { pause_ = std::chrono::microseconds(20); }
  void wait() {
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(pause_ * 2, std::chrono::microseconds(1000));
  }

 private:
  std::chrono::microseconds pause_{20};
};

nlohmann::json parse(const MpiWorld::Message& m) {
  nlohmann::json j = nlohmann::json::parse(m.bytes, nullptr, false);
  if (!j.is_object())
    throw std::runtime_error("MPI: rank " + std::to_string(m.source) + " sent a message that is not a JSON object");
  return j;
}

}  // namespace

RankPool::RankPool(const MpiWorld& world) : world_(world) {
  if (!world.leader()) throw std::logic_error("RankPool belongs to rank 0");
}

RankPool::~RankPool() {
  for (int r = 1; r < world_.size(); ++r) {
    try {
      world_.send(r, kStop, "{}");
    } catch (const std::exception&) {  // a rank that is gone: mpirun ends the job anyway
    }
  }
}

StudyExecutor RankPool::executor() {
  return [this](const Study& study, CsvLog& log, const RunnerOptions& options) { return run(study, log, options); };
}

StudySummary RankPool::run(const Study& study, CsvLog& log, const RunnerOptions& options) {
  if (!world_.distributed()) return runStudy(study, log, options);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const std::vector<const RunSpec*> pending = pendingRuns(study, log.existingRows());
  const RunContext base = studyRunContext(log, options);
  StudySummary summary;
  summary.progress.total = study.runs.size();
  summary.progress.skipped = study.runs.size() - pending.size();

  std::vector<int> idle;
  for (int r = world_.size() - 1; r >= 1; --r) idle.push_back(r);  // rank 1 first
  std::map<int, std::pair<unsigned, std::size_t>> inFlight;        // rank -> (sequence, pending index)
  std::size_t next = 0;
  Backoff backoff;
  while (true) {
    if (!cancelled_ && options.cancel && options.cancel->load()) {
      cancelled_ = true;
      for (const auto& [rank, run] : inFlight) world_.send(rank, kCancel, nlohmann::json{{"seq", run.first}}.dump());
    }
    while (!cancelled_ && next < pending.size() && !idle.empty()) {
      const int rank = idle.back();
      idle.pop_back();
      const unsigned seq = ++sequence_;
      world_.send(rank, kWork,
                  nlohmann::json{{"seq", seq},
                                 {"spec", toJson(*pending[next])},
                                 {"trace_dir", base.traceDir.string()},
                                 {"scratch_dir", base.scratchDir.string()}}
                      .dump());
      inFlight[rank] = {seq, next++};
    }
    if (inFlight.empty() && (cancelled_ || next >= pending.size())) break;
    const auto message = world_.poll(std::nullopt, kResult);
    if (!message) {
      backoff.wait();
      continue;
    }
    backoff.reset();
    const nlohmann::json result = parse(*message);
    const auto it = inFlight.find(message->source);
    if (it == inFlight.end() || result.at("seq").get<unsigned>() != it->second.first)
      throw std::runtime_error("MPI: rank " + std::to_string(message->source) + " reported a run it was not given");
    const RunSpec& spec = *pending[it->second.second];
    inFlight.erase(it);
    idle.push_back(message->source);
    if (cancelled_ || result.at("abandoned").get<bool>()) continue;  // not written: a rerun does it again
    RunRecord record;  // what the progress display reads: the run and whether it was valid
    record.spec = spec;
    record.valid = result.at("valid").get<bool>();
    log.append(result.at("cells").get<std::vector<std::string>>());
    ++summary.progress.done;
    if (!record.valid) ++summary.progress.invalid;
    summary.progress.elapsedSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    summary.progress.last = &record;
    if (options.progress) options.progress(summary.progress);
    summary.progress.last = nullptr;
  }
  summary.progress.elapsedSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.cancelled = summary.progress.done + summary.progress.skipped < summary.progress.total;
  return summary;
}

void serveRuns(const MpiWorld& world, const std::atomic<bool>* cancel) {
  Backoff backoff;
  while (true) {
    const MpiWorld::Message message = world.receive(0);
    if (message.tag == kStop) return;
    if (message.tag == kCancel) continue;  // for a run already reported
    if (message.tag != kWork) throw std::runtime_error("MPI: rank 0 sent an unknown message");
    const nlohmann::json work = parse(message);
    const unsigned seq = work.at("seq").get<unsigned>();
    const RunSpec spec = runSpecFromJson(work.at("spec"));

    std::atomic<bool> stop{false}, abandon{false}, done{false};
    Termination study;
    study.cancelOn(&abandon);
    RunContext context;
    context.stop = &stop;
    context.study = &study;
    context.traceDir = work.at("trace_dir").get<std::string>();
    context.scratchDir = work.at("scratch_dir").get<std::string>();
    RunRecord record;
    {
      // The run on a thread of its own: this one, the only one that may call MPI, listens
      // for rank 0's cancel meanwhile.
      std::jthread runner([&] {
        record = executeRun(spec, context);
        done = true;
      });
      backoff.reset();
      while (!done) {
        if (cancel && cancel->load()) abandon = true;
        if (const auto c = world.poll(0, kCancel); c && parse(*c).at("seq").get<unsigned>() == seq) abandon = true;
        backoff.wait();
      }
    }
    world.send(
        0, kResult,
        nlohmann::json{{"seq", seq}, {"cells", record.cells()}, {"valid", record.valid}, {"abandoned", abandon.load()}}
            .dump());
  }
}

}  // namespace sbcorla
