#include "milp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "CbcEventHandler.hpp"
#include "CbcModel.hpp"
#include "CbcSolver.hpp"
#include "ClpEventHandler.hpp"
#include "CoinPackedMatrix.hpp"
#include "OsiClpSolverInterface.hpp"

namespace sbcorla::detail {

namespace {

constexpr int kPreprocessLimit = 20000;  // columns

/// Asks CBC to stop when the termination fires (cancellation, or a time limit that CBC's
/// own -sec would only see later). CBC clones handlers, so the pointer is shared.
class StopHandler final : public CbcEventHandler {
 public:
  explicit StopHandler(const Termination* termination) : stop_(termination) {}
  CbcAction event(CbcEvent) override { return stop_ && stop_->shouldStop(0) ? stop : noAction; }
  [[nodiscard]] CbcEventHandler* clone() const override { return new StopHandler(*this); }

 private:
  const Termination* stop_;
};

/// The same for Clp's simplex (the root LP of a large model takes seconds): asked at the end
/// of every iteration, it stops the LP (status 5) when the termination fires.
class LpStopHandler final : public ClpEventHandler {
 public:
  explicit LpStopHandler(const Termination* termination) : stop_(termination) {}
  int event(Event which) override { return which == endOfIteration && stop_ && stop_->shouldStop(0) ? 0 : -1; }
  [[nodiscard]] ClpEventHandler* clone() const override { return new LpStopHandler(*this); }

 private:
  const Termination* stop_;
};

}  // namespace

std::size_t Milp::nonzeros() const { return rows.nonzeros(); }

MilpResult solveMilp(const Milp& m, const MilpOptions& options) {
  // The budget counts from here: loading a large model takes a good part of a second.
  const auto began = std::chrono::steady_clock::now();
  const auto secondsLeft = [&] {
    return std::max(0.01,
                    options.seconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
  };
  const int n = static_cast<int>(m.objective.size());
  // Row-ordered arrays in one go (appending rows one by one is quadratic in CoinUtils).
  std::vector<CoinBigIndex> start;
  std::vector<int> length, index;
  std::vector<double> element;
  start.reserve(m.rows.size());
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const auto r = m.rows[i];
    start.push_back(static_cast<CoinBigIndex>(index.size()));
    length.push_back(static_cast<int>(r.size()));
    for (const auto& [c, v] : r) {
      index.push_back(c);
      element.push_back(v);
    }
  }
  const CoinPackedMatrix matrix(false, n, static_cast<int>(m.rows.size()), static_cast<CoinBigIndex>(index.size()),
                                element.data(), index.data(), start.data(), length.data());
  const std::vector<double> lower(static_cast<std::size_t>(n), 0.0), upper(static_cast<std::size_t>(n), 1.0);
  OsiClpSolverInterface solver;
  solver.loadProblem(matrix, lower.data(), upper.data(), m.objective.data(), m.rowLower.data(), m.rowUpper.data());
  solver.messageHandler()->setLogLevel(0);
  for (int c = 0; c < n; ++c) solver.setInteger(c);
  // The root LP of a large model can take longer than the whole budget (degenerate
  // linking rows); CBC's -sec is only checked after it, Clp's own limit inside it.
  solver.getModelPtr()->setMaximumWallSeconds(secondsLeft());
  const LpStopHandler lpHandler(options.stop);
  solver.getModelPtr()->passInEventHandler(&lpHandler);
  // The root LP solved here first: its optimum bounds the objective whatever CBC does
  // next (CBC's own bound is unknown when its preprocessing or heuristics use up the time
  // before its search starts), and its basis starts CBC's root.
  double rootBound = -std::numeric_limits<double>::infinity();
  solver.initialSolve();
  if (solver.isProvenOptimal()) rootBound = solver.getObjValue();
  // The root LP stopped by the clock or a stop: CBC would only redo it, and copying a large
  // model into CBC and its preprocessing take seconds that no longer exist (D-100's model
  // of 2.9 million nonzeros: 2.3 s past the limit).
  if (!solver.isProvenOptimal() && !solver.isProvenPrimalInfeasible() && !solver.isProvenDualInfeasible()) {
    MilpResult r;
    r.bound = rootBound;
    return r;
  }
  // An integral root (small models, the charged bound's in the main) is the optimum: CBC's
  // start-up would cost more than the model.
  if (solver.isProvenOptimal() && !options.cutoff) {
    const double* x = solver.getColSolution();
    if (std::all_of(x, x + n, [](double v) { return std::abs(v - std::round(v)) <= 1e-9; })) {
      MilpResult r;
      r.values.assign(x, x + n);
      for (double& v : r.values) v = std::round(v);
      r.objective = r.bound = r.rootBound = rootBound;
      r.proven = true;
      return r;
    }
  }
  // Within the gap of the cutoff (a known solution) already: CBC, which only looks below
  // the cutoff, would never see that it may stop.
  if (options.cutoff && options.absoluteGap > 0 && rootBound >= *options.cutoff - options.absoluteGap) {
    MilpResult r;
    r.rootBound = r.bound = rootBound;
    return r;
  }
  const double seconds = secondsLeft();
  solver.getModelPtr()->setMaximumWallSeconds(seconds);
  CbcModel model(solver);
  const StopHandler handler(options.stop);
  model.passInEventHandler(&handler);
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  model.setLogLevel(0);
  // SBCORLA_CBC_LOG=1 shows CBC's own log (for diagnosing hard models).
  const char* log = std::getenv("SBCORLA_CBC_LOG");
  model.setLogLevel(log ? 1 : 0);
  if (!m.priority.empty()) {
    model.findIntegers(true);
    model.passInPriorities(m.priority.data(), false);
  }
  std::vector<std::string> args{"sbcorla",
                                "-log",
                                log ? "1" : "0",
                                "-timeMode",
                                "elapsed",
                                "-sec",
                                fmt::format("{:.3f}", seconds),
                                "-allow",
                                fmt::format("{:.9g}", options.absoluteGap)};
  if (!options.zeroHalfCuts) {
    args.emplace_back("-zeroHalfCuts");
    args.emplace_back("off");
  }
  if (options.cutoff) {
    args.emplace_back("-cutoff");
    args.push_back(fmt::format("{:.12g}", *options.cutoff));
  }
  // On large models CBC's preprocessing eats the time without a first solution (measured
  // on application A: none in 17 s with it, one in 30 s without); small ones gain from it.
  if (n > kPreprocessLimit) {
    args.emplace_back("-preprocess");
    args.emplace_back("off");
  }
  args.emplace_back("-solve");
  args.emplace_back("-quit");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CbcMain1(
      static_cast<int>(argv.size()), argv.data(), model, [](CbcModel*, int) { return 0; }, data);

  MilpResult r;
  r.rootBound = rootBound;
  const bool stopped = model.isSecondsLimitReached() || (options.stop && options.stop->shouldStop(0));
  r.proven = !stopped && (model.isProvenOptimal() || model.isProvenInfeasible());
  // Stopped inside the root LP, CBC's "best possible" is that unfinished LP's objective,
  // which bounds nothing (measured: above the LP optimum); once Clp has finished the root
  // (its solver is left optimal) CBC's bound holds.
  const bool rootUnfinished = stopped && model.getNodeCount() == 0 && !model.solver()->isProvenOptimal();
  r.bound =
      std::max(rootBound, rootUnfinished ? -std::numeric_limits<double>::infinity() : model.getBestPossibleObjValue());
  if (model.bestSolution() && (!options.cutoff || model.getObjValue() < *options.cutoff)) {
    r.values.assign(model.bestSolution(), model.bestSolution() + n);
    r.objective = model.getObjValue();
  }
  if (r.proven) r.bound = r.found() ? r.objective : options.cutoff.value_or(r.bound);
  return r;
}

}  // namespace sbcorla::detail
