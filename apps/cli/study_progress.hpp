#pragma once
// The progress of a study's runs on stderr, for the commands that run studies (experiment,
// tune): a bar redrawn in place on a terminal, otherwise a line at most every 10 s and at the
// end.

#include <string>

#include "sbcorla/experiment/runner.hpp"

namespace sbcorla::cli {

/// Seconds as m:ss, or h:mm:ss from an hour.
[[nodiscard]] std::string clockText(double seconds);

class StudyProgressDisplay {
 public:
  /// `tty`: stderr is a terminal. `prefix` starts every line ("round 2/3: ").
  explicit StudyProgressDisplay(bool tty, std::string prefix = {}) : tty_(tty), prefix_(std::move(prefix)) {}

  void update(const StudyProgress& p);
  /// Ends the bar's line on a terminal.
  void finish() const;

 private:
  bool tty_;
  std::string prefix_;
  double nextLine_ = 0;
};

}  // namespace sbcorla::cli
