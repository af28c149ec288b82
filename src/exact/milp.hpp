#pragma once
// A small sparse binary MILP and its solution by CBC (CbcMain0/CbcMain1, with CBC's
// preprocessing, cuts and heuristics), stopped by a Termination through an event handler.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "sbcorla/search/termination.hpp"

namespace sbcorla::detail {

/// A MILP's rows in one array (compressed rows): a model of half a million rows is three
/// allocations, so it is freed at once (freeing D-100's 496,193 row vectors took 0.1 s,
/// past the time limit).
class MilpRows {
 public:
  using Term = std::pair<int, double>;
  void push_back(const std::vector<Term>& terms) {
    terms_.insert(terms_.end(), terms.begin(), terms.end());
    start_.push_back(terms_.size());
  }
  [[nodiscard]] std::size_t size() const { return start_.size() - 1; }
  [[nodiscard]] bool empty() const { return size() == 0; }
  /// The terms of row i.
  [[nodiscard]] std::span<const Term> operator[](std::size_t i) const {
    return {terms_.data() + start_[i], terms_.data() + start_[i + 1]};
  }
  [[nodiscard]] std::size_t nonzeros() const { return terms_.size(); }

 private:
  std::vector<Term> terms_;
  std::vector<std::size_t> start_{0};
};

/// Binary columns, rows `lower <= a.x <= upper`.
struct Milp {
  std::vector<double> objective;
  MilpRows rows;
  std::vector<double> rowLower, rowUpper;
  /// Branching priorities by column (lower first; empty: CBC's own order).
  std::vector<int> priority;

  int column(double cost) {
    objective.push_back(cost);
    return static_cast<int>(objective.size()) - 1;
  }
  void row(const std::vector<std::pair<int, double>>& terms, double lower, double upper) {
    rows.push_back(terms);
    rowLower.push_back(lower);
    rowUpper.push_back(upper);
  }
  [[nodiscard]] std::size_t nonzeros() const;
};

/// Seconds CBC needs per nonzero to load a model and presolve its root LP, steps that do not
/// look at the clock (docs/exact.md): a model is not started with less time left than that.
inline constexpr double kCbcSecondsPerNonzero = 2e-6;

/// Whether `seconds` left (none: no limit) are enough to start a model of `nonzeros`.
[[nodiscard]] inline bool timeToLoad(std::optional<double> seconds, std::size_t nonzeros) {
  return !seconds || *seconds > kCbcSecondsPerNonzero * static_cast<double>(nonzeros);
}

struct MilpOptions {
  double seconds = 1e7;
  double absoluteGap = 0;        ///< objective gap at which CBC may stop
  std::optional<double> cutoff;  ///< only solutions with objective below it are wanted
  const Termination* stop = nullptr;
  /// CBC's zero-half cuts: one pass at the root can take seconds without looking at the
  /// clock (measured: 3.5 s of a 4.3 s limit on the charged bound's model at A-250).
  bool zeroHalfCuts = true;
};

struct MilpResult {
  std::vector<double> values;  ///< the best solution (empty when none)
  double objective = 0;
  double bound = 0;  ///< proven lower bound on the objective (with the cutoff)
  double rootBound = -std::numeric_limits<double>::infinity();  ///< the root LP's optimum (-inf: unfinished)
  bool proven = false;                                          ///< optimal, or no solution below the cutoff exists
  [[nodiscard]] bool found() const { return !values.empty(); }
};

MilpResult solveMilp(const Milp& milp, const MilpOptions& options);

}  // namespace sbcorla::detail
