#include "sbcorla/chunks/eca.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/chunks/chunk_assembler.hpp"
#include "sbcorla/search/incumbent.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla {

namespace {
constexpr std::uint64_t kReportEveryOrderings = 1000;
}

namespace {
ParamTable<EcaParams> chunkSearchTable(const char* owner, bool randomised) {
  ParamTable<EcaParams> t(owner);
  t.add("trials", SBCORLA_FIELD(trials), anyValue<std::uint64_t>(),
        randomised ? "random robot-type orderings (0: 10000)" : "robot-type orderings (0: all)");
  if (randomised) t.add("seed", SBCORLA_FIELD(seed), anyValue<std::uint64_t>(), "random seed");
  t.add("max_bindings", SBCORLA_FIELD(maxBindings), atLeast<std::size_t>(1), "helper bindings tried per chunk part",
        "max bindings");
  t.add("prior_strength", SBCORLA_FIELD(priorStrength), above(0.0),
        "pseudo-observations of a chunk's declared success against its execution record", "prior strength");
  t.rule([](const EcaParams& p) {
    if (p.limits.perTypeAndOutput < 1 || p.limits.perRobotType < 1)
      throw std::invalid_argument("chunk library limits must be >= 1");
  });
  return t;
}
}  // namespace

const ParamTable<EcaParams>& ecaParamTable() {
  static const ParamTable<EcaParams> table = chunkSearchTable("eca", false);
  return table;
}

const ParamTable<EcaParams>& eraParamTable() {
  static const ParamTable<EcaParams> table = chunkSearchTable("era", true);
  return table;
}

void EcaParams::validate() const { eraParamTable().check(*this); }

ChunkSearchSolver::ChunkSearchSolver(EcaParams params, bool randomised, std::shared_ptr<const LearnedStore> store)
    : params_(params), randomised_(randomised), store_(std::move(store)) {
  params_.validate();
}

ChunkSearchSolver::ChunkSearchSolver(EcaParams params, bool randomised, std::vector<FirstLevelChunk> chunks,
                                     ChunkRecords records)
    : params_(params), randomised_(randomised), chunks_(std::move(chunks)), records_(std::move(records)) {
  params_.validate();
}

std::string ChunkSearchSolver::summary(const SolveResult& r) const {
  const auto& x = r.stats.extra;
  return fmt::format(
      "first solution {}, {} orderings in {:.4f} s ({}), {} relevant chunks of {} ({} with changed definitions), {} "
      "second-level chunks",
      firstSolutionText(r.stats), r.stats.iterations, r.stats.elapsedSeconds, stopReasonName(r.stats.stoppedBy),
      x.value("chunks_relevant", 0), x.value("chunks_offered", 0), x.value("chunks_rejected_definitions", 0),
      x.value("second_level_chunks", 0));
}

SolveResult ChunkSearchSolver::solve(const Problem& problem, const Termination& termination,
                                     const ProgressFn& progress) {
  const Team& team = problem.team;
  std::vector<FirstLevelChunk> chunks;
  SkippedRows unreadable;  // stored rows that are not even chunks (not JSON, fields of the wrong type)
  ChunkRanking ranking{records_, params_.priorStrength};
  if (chunks_) {
    chunks = *chunks_;
  } else if (store_) {
    chunks = store_->relevantTo(problem, &unreadable);  // through the indexes: required outputs, playable roles
    ranking.records = store_->records();
  }
  const double loaded = termination.elapsed();
  const std::size_t offered = chunks.size() + unreadable.size();
  const ChunkLibrary library(problem, std::move(chunks), params_.limits, ranking);
  const double built = termination.elapsed();
  const std::size_t malformed = library.rejectedMalformed() + unreadable.size();
  if (malformed > 0 && hooks_.warning)
    hooks_.warning(
        fmt::format("{} of the {} chunks read are not chunks harvesting makes (a cycle, an edge out of "
                    "range, ...; written by another program?) and were skipped{}",
                    malformed, offered, skippedRowsSuffix(unreadable)));

  // The ordering: one entry per robot that some chunk covers, its type's index; the k-th
  // occurrence of a type is the k-th robot of that type (ids ascending).
  std::vector<std::string> types;
  std::vector<std::vector<RobotId>> robotsOf;
  for (RobotId r = 0; r < team.robotCount(); ++r) {
    const std::string& type = team.robot(r).type;
    if (library.forType(type).empty()) continue;
    auto it = std::find(types.begin(), types.end(), type);
    if (it == types.end()) {
      types.push_back(type);
      robotsOf.emplace_back();
      it = types.end() - 1;
    }
    robotsOf[static_cast<std::size_t>(it - types.begin())].push_back(r);
  }
  std::vector<std::size_t> order;
  for (std::size_t t = 0; t < types.size(); ++t) order.insert(order.end(), robotsOf[t].size(), t);

  Incumbent best(problem, termination, progress);
  ChunkAssembler assembler(problem, library);
  Rng rng(params_.seed);
  const std::uint64_t trials = params_.trials ? params_.trials : (randomised_ ? 10000 : 0);
  std::uint64_t iterations = 0;
  bool exhausted = false;
  StopReason stopped = StopReason::Completed;
  std::vector<std::size_t> next(types.size());
  std::vector<std::size_t> tryOrder;
  for (;;) {
    if (const auto reason = termination.check(iterations)) {
      stopped = *reason;
      break;
    }
    if (trials && iterations >= trials) {
      stopped = StopReason::IterationLimit;
      break;
    }
    if (randomised_) rng.shuffle(order);
    assembler.reset();
    std::fill(next.begin(), next.end(), 0);
    // One ordering of ten thousand robots takes seconds: the stop is asked every few robots,
    // and an ordering cut short offers what it has placed (the loop's check then ends it).
    constexpr std::size_t kPollEvery = 16;
    std::size_t placed = 0;
    bool cut = false;
    for (std::size_t t : order) {
      if (++placed % kPollEvery == 0 && termination.checkInherited()) {
        cut = true;
        break;
      }
      const RobotId robot = robotsOf[t][next[t]++];
      const auto& options = library.forType(types[t]);
      tryOrder.resize(options.size());
      for (std::size_t i = 0; i < options.size(); ++i) tryOrder[i] = i;
      if (randomised_) rng.shuffle(tryOrder);
      for (std::size_t i : tryOrder)
        if (assembler.assign(robot, options[i], params_.maxBindings)) break;
    }
    best.setIterations(++iterations);
    if (!best.offer(assembler.solution()) && iterations % kReportEveryOrderings == 0) best.report(false);
    if (cut) continue;  // neither exhausted nor advanced: the check above ends the run
    if (best.figures().complete && !randomised_ && types.size() <= 1) {
      exhausted = true;  // one type: every ordering is the same
      break;
    }
    if (!randomised_ && !std::next_permutation(order.begin(), order.end())) {
      exhausted = true;
      break;
    }
  }

  SolveResult result = best.result(exhausted ? SolveStatus::Infeasible : SolveStatus::Timeout, stopped);
  nlohmann::json uncovered = nlohmann::json::array();
  for (const CoverageGap& g : library.gaps()) {
    UncoveredRobots& u = result.stats.uncovered.emplace_back();
    u.robotType = g.robotType;
    for (RobotId r : g.robots) u.robots.push_back(team.robot(r).id);
    u.missingTypes = g.missingTypes;
    uncovered.push_back({{"robot_type", u.robotType}, {"robots", u.robots}, {"missing_types", u.missingTypes}});
  }
  result.stats.preprocessSeconds = built;
  result.stats.extra = {{"chunks_offered", offered},
                        {"chunks_relevant", library.relevant().size()},
                        {"chunks_rejected_definitions", library.rejectedDefinitions()},
                        {"chunks_rejected_by_record", library.rejectedByRecord()},
                        {"chunks_rejected_malformed", malformed},
                        {"second_level_chunks", library.secondLevelCount()},
                        {"load_s", loaded},
                        {"second_level_s", built - loaded},
                        {"orderings_exhausted", exhausted},
                        {"uncovered", uncovered}};
  if (randomised_) result.stats.extra["seed"] = params_.seed;
  return result;
}

}  // namespace sbcorla
