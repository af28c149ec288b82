#include "sbcorla/experiment/runner.hpp"

#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

namespace sbcorla {

std::vector<const RunSpec*> pendingRuns(const Study& study, const std::vector<std::vector<std::string>>& rows) {
  const std::size_t n = identityColumns().size();
  std::set<std::string> done;
  for (const auto& row : rows)
    if (row.size() >= n)
      done.insert(joinKey(std::vector<std::string>(row.begin(), row.begin() + static_cast<long>(n))));
  std::vector<const RunSpec*> pending;
  for (const RunSpec& r : study.runs)
    if (!done.contains(r.key())) pending.push_back(&r);
  return pending;
}

RunContext studyRunContext(const CsvLog& log, const RunnerOptions& options) {
  RunContext context;
  context.traceDir =
      options.traceDir.empty() ? log.file().parent_path() / (log.file().stem().string() + "-traces") : options.traceDir;
  context.scratchDir = options.scratchDir.empty() ? std::filesystem::temp_directory_path() : options.scratchDir;
  return context;
}

StudySummary runStudy(const Study& study, CsvLog& log, const RunnerOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const std::vector<const RunSpec*> pending = pendingRuns(study, log.existingRows());
  StudySummary summary;
  summary.progress.total = study.runs.size();
  summary.progress.skipped = study.runs.size() - pending.size();

  unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, pending.size())));
  RunContext base = studyRunContext(log, options);

  const auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  // Every run's termination is a child of the study's, so a cancellation reaches it at once.
  Termination studyTermination;
  studyTermination.cancelOn(options.cancel);
  base.study = &studyTermination;
  std::vector<std::unique_ptr<std::atomic<bool>>> stops;
  for (unsigned i = 0; i < jobs; ++i) stops.push_back(std::make_unique<std::atomic<bool>>(false));
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  {
    std::vector<std::jthread> workers;
    for (unsigned w = 0; w < jobs; ++w)
      workers.emplace_back([&, w] {
        RunContext ctx = base;
        ctx.stop = stops[w].get();
        while (true) {
          ctx.stop->store(false);
          if (cancelled()) return;
          const std::size_t i = next.fetch_add(1);
          if (i >= pending.size()) return;
          const RunRecord rec = executeRun(*pending[i], ctx);
          if (cancelled()) return;  // abandoned: not written, a rerun does it again
          std::lock_guard lock(mutex);
          log.append(rec.cells());
          ++summary.progress.done;
          if (!rec.valid) ++summary.progress.invalid;
          summary.progress.elapsedSeconds = std::chrono::duration<double>(Clock::now() - start).count();
          summary.progress.last = &rec;
          if (options.progress) options.progress(summary.progress);
          summary.progress.last = nullptr;
        }
      });
  }
  summary.progress.elapsedSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.cancelled = summary.progress.done + summary.progress.skipped < summary.progress.total;
  return summary;
}

}  // namespace sbcorla
