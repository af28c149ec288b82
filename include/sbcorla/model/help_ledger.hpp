#pragma once
/// @file help_ledger.hpp
/// @brief MTH bookkeeping for solvers that grow a solution and roll it back: which robots
/// each robot sends to, with an undo log (spec section 3: at most max_help receivers).

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "sbcorla/model/ids.hpp"

namespace sbcorla {

class HelpLedger {
 public:
  /// @brief Forgets every link; `robots` robots, each sending to at most `maxHelp`.
  void reset(std::size_t robots, int maxHelp) {
    receivers_.assign(robots, {});
    log_.clear();
    maxHelp_ = static_cast<std::size_t>(std::max(0, maxHelp));
  }
  /// @brief Records a link from -> to unless `from` already helps max_help other robots.
  bool allow(RobotId from, RobotId to) {
    auto& list = receivers_[from];
    if (std::find(list.begin(), list.end(), to) != list.end()) return true;
    if (list.size() >= maxHelp_) return false;
    list.push_back(to);
    log_.emplace_back(from, to);
    return true;
  }
  /// @brief The robots `from` sends to.
  [[nodiscard]] std::size_t helped(RobotId from) const { return receivers_[from].size(); }
  /// @brief A point to roll back to.
  [[nodiscard]] std::size_t mark() const { return log_.size(); }
  /// @brief Forgets the links recorded since `mark`.
  void rollback(std::size_t mark) {
    while (log_.size() > mark) {
      auto& to = receivers_[log_.back().first];
      to.erase(std::find(to.begin(), to.end(), log_.back().second));
      log_.pop_back();
    }
  }

 private:
  std::vector<std::vector<RobotId>> receivers_;
  std::vector<std::pair<RobotId, RobotId>> log_;
  std::size_t maxHelp_ = 0;
};

}  // namespace sbcorla
