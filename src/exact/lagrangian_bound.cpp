#include "lagrangian_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sbcorla::detail {

namespace {

constexpr double kInfinite = 1e20;  // |bounds| beyond it are absent (the models use 1e30)

/// The relaxed problem: columns alone, at most one per convexity row, priced by the
/// multipliers of the other rows (kept column-major for the pricing).
class Relaxation {
 public:
  Relaxation(const Milp& m, const LagrangianOptions& o) : m_(m), nCols_(m.objective.size()), nRows_(m.rows.size()) {
    relaxed_.assign(nRows_, 0);
    for (std::size_t i = 0; i < nRows_; ++i) relaxed_[i] = m.rowLower[i] <= -kInfinite && m.rowUpper[i] < kInfinite;
    groupOf_.assign(nCols_, -1);
    groups_ = o.convexityRows.size();
    for (std::size_t g = 0; g < groups_; ++g) {
      const auto row = static_cast<std::size_t>(o.convexityRows[g]);
      relaxed_[row] = 0;
      for (const auto& [c, v] : m.rows[row]) groupOf_[static_cast<std::size_t>(c)] = static_cast<int>(g);
    }
    fixed_.assign(nCols_, 0);
    for (std::size_t c = 0; c < std::min(nCols_, o.fixedOne.size()); ++c) fixed_[c] = o.fixedOne[c];
    start_.assign(nCols_ + 1, 0);
    for (std::size_t i = 0; i < nRows_; ++i)
      if (relaxed_[i])
        for (const auto& [c, v] : m.rows[i]) ++start_[static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 0; c < nCols_; ++c) start_[c + 1] += start_[c];
    rowOf_.resize(start_.back());
    value_.resize(start_.back());
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < nRows_; ++i)
      if (relaxed_[i])
        for (const auto& [c, v] : m.rows[i]) {
          const std::size_t at = next[static_cast<std::size_t>(c)]++;
          rowOf_[at] = static_cast<std::uint32_t>(i);
          value_[at] = v;
        }
  }

  [[nodiscard]] std::size_t rows() const { return nRows_; }
  [[nodiscard]] std::size_t columns() const { return nCols_; }
  [[nodiscard]] bool relaxed(std::size_t row) const { return relaxed_[row] != 0; }

  /// The bound at `lambda`; `x` gets the subproblem's choice, `rc` the reduced costs and
  /// `groupBest` each group's smallest (<= 0: choosing none costs 0).
  double evaluate(const std::vector<double>& lambda, std::vector<double>& x, std::vector<double>& rc,
                  std::vector<double>& groupBest) const {
    double bound = 0;
    for (std::size_t i = 0; i < nRows_; ++i)
      if (relaxed_[i]) bound -= lambda[i] * m_.rowUpper[i];
    groupBest.assign(groups_, 0.0);
    std::vector<std::size_t> arg(groups_, nCols_);
    x.assign(nCols_, 0.0);
    rc.resize(nCols_);
    for (std::size_t c = 0; c < nCols_; ++c) {
      double r = m_.objective[c];
      for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) r += lambda[rowOf_[k]] * value_[k];
      rc[c] = r;
      if (fixed_[c] || (groupOf_[c] < 0 && r < 0)) {
        x[c] = 1;
        bound += r;
      } else if (groupOf_[c] >= 0 && r < groupBest[static_cast<std::size_t>(groupOf_[c])]) {
        groupBest[static_cast<std::size_t>(groupOf_[c])] = r;
        arg[static_cast<std::size_t>(groupOf_[c])] = c;
      }
    }
    for (std::size_t g = 0; g < groups_; ++g)
      if (arg[g] < nCols_) {
        x[arg[g]] = 1;
        bound += groupBest[g];
      }
    return bound;
  }

  /// The relaxed rows' violation a.x - b by (a possibly fractional) x.
  void violation(const std::vector<double>& x, std::vector<double>& out) const {
    out.assign(nRows_, 0.0);
    for (std::size_t i = 0; i < nRows_; ++i)
      if (relaxed_[i]) out[i] = -m_.rowUpper[i];
    for (std::size_t c = 0; c < nCols_; ++c)
      if (x[c] != 0)
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) out[rowOf_[k]] += value_[k] * x[c];
  }

  /// How much setting each column to 1 raises the bound at least (0 where x has it).
  [[nodiscard]] std::vector<double> penalties(const std::vector<double>& x, const std::vector<double>& rc,
                                              const std::vector<double>& groupBest) const {
    std::vector<double> p(nCols_, 0.0);
    for (std::size_t c = 0; c < nCols_; ++c)
      if (x[c] == 0 && !fixed_[c])
        p[c] = groupOf_[c] >= 0 ? rc[c] - groupBest[static_cast<std::size_t>(groupOf_[c])] : rc[c];
    return p;
  }

 private:
  const Milp& m_;
  std::size_t nCols_, nRows_, groups_ = 0;
  std::vector<char> relaxed_, fixed_;
  std::vector<int> groupOf_;
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> rowOf_;
  std::vector<double> value_;
};

}  // namespace

// The volume algorithm (Barahona and Anbil, 2000): trial multipliers move from the best
// ones along the violation by a running average of the subproblem's choices (an
// approximate primal solution), and become the best ones only when they raise the bound.
// Plain subgradient steps zigzag on these degenerate models (measured on application A at
// 10 robots: 34.9 after 15,000 steps, where the LP optimum is 40.85).
LagrangianResult lagrangianBound(const Milp& m, const LagrangianOptions& o) {
  constexpr double kAlphaMax = 0.1;  // weight of the newest choice in the average
  constexpr int kRedLimit = 20;      // trials without a better bound before the step shrinks
  const Relaxation rel(m, o);
  const std::size_t nRows = rel.rows();
  LagrangianResult result;
  std::vector<double> center(nRows, 0.0), trial(nRows), v(nRows), x, rc, groupBest, average, g, va;
  for (std::size_t i = 0; i < std::min(nRows, o.initial.size()); ++i)
    if (rel.relaxed(i)) center[i] = std::max(0.0, o.initial[i]);
  double best = rel.evaluate(center, average, rc, groupBest);
  result.iterations = 1;
  double factor = 0.1;
  int red = 0;
  rel.violation(average, va);  // the violation by the average, kept up to date (it is affine)
  for (int it = 1; it < o.maxIterations; ++it) {
    if (o.stop && o.stop->shouldStop(0)) break;
    const double target = o.upperBound - best;
    if (target <= 1e-9 * std::max(1.0, std::abs(o.upperBound)) || best >= o.stopAt)
      break;  // the known solution is optimal
    double norm = 0;
    for (std::size_t i = 0; i < nRows; ++i) {  // (kept rows have no violation: 0)
      v[i] = center[i] <= 0 && va[i] < 0 ? 0.0 : va[i];
      norm += v[i] * v[i];
    }
    if (norm <= 1e-18) break;  // the averaged choice satisfies every relaxed row with no slack to price
    const double step = factor * target / norm;
    for (std::size_t i = 0; i < nRows; ++i) trial[i] = std::max(0.0, center[i] + step * v[i]);
    const double bound = rel.evaluate(trial, x, rc, groupBest);
    ++result.iterations;
    rel.violation(x, g);
    // The average moves towards the newest choice by the weight that shortens the new
    // direction most (within the bound).
    double gg = 0, gv = 0, vv = 0;
    for (std::size_t i = 0; i < nRows; ++i) {
      gg += g[i] * g[i];
      gv += g[i] * v[i];
      vv += v[i] * v[i];
    }
    const double denom = gg - 2 * gv + vv;
    const double a = std::clamp(denom > 0 ? (vv - gv) / denom : kAlphaMax, kAlphaMax / 10, kAlphaMax);
    for (std::size_t i = 0; i < nRows; ++i) va[i] = a * g[i] + (1 - a) * va[i];
    for (std::size_t c = 0; c < average.size(); ++c) average[c] = a * x[c] + (1 - a) * average[c];
    if (bound > best + 1e-9 * std::max(1.0, std::abs(best))) {
      best = bound;
      center.swap(trial);
      red = 0;
      if (gv >= 0) factor = std::min(2.0, factor * 1.1);  // "green": the step could be longer
    } else if (++red >= kRedLimit) {
      factor *= 0.66;
      red = 0;
      if (factor < 1e-6) break;
    }
  }
  // The penalties at the best multipliers (evaluated again: the same bound).
  result.bound = rel.evaluate(center, x, rc, groupBest);
  result.penalty = rel.penalties(x, rc, groupBest);
  result.primal = std::move(average);
  result.found = true;
  return result;
}

}  // namespace sbcorla::detail
