#include "study_progress.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace sbcorla::cli {

std::string clockText(double seconds) {
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

void StudyProgressDisplay::update(const StudyProgress& p) {
  const std::size_t todo = p.total - p.skipped;
  const double eta = p.done ? p.elapsedSeconds / static_cast<double>(p.done) * static_cast<double>(todo - p.done) : 0;
  const std::string last = p.last ? p.last->spec.label() : std::string();
  if (tty_) {
    constexpr int width = 30;
    const int filled = todo ? static_cast<int>(width * p.done / todo) : width;
    fmt::print(stderr, "\r\033[K{}[{}{}] {}/{} runs{} {} elapsed, ~{} left  {}", prefix_, std::string(filled, '#'),
               std::string(width - filled, '.'), p.done, todo, p.invalid ? fmt::format(" ({} INVALID)", p.invalid) : "",
               clockText(p.elapsedSeconds), clockText(eta), last.substr(0, 60));
    std::fflush(stderr);
  } else if (p.done == todo || p.elapsedSeconds >= nextLine_) {
    nextLine_ = p.elapsedSeconds + 10;
    fmt::print(stderr, "{}[{}] {}/{} runs done{}, ~{} left; last: {}\n", prefix_, clockText(p.elapsedSeconds), p.done,
               todo, p.invalid ? fmt::format(" ({} invalid)", p.invalid) : "", clockText(eta), last);
  }
}

void StudyProgressDisplay::finish() const {
  if (tty_) fmt::print(stderr, "\n");
}

}  // namespace sbcorla::cli
