#pragma once
// What the two readers of Figure 4.2's text format share (chunk_text.cpp reads chunks,
// coalition_text.cpp coalition templates, each skipping the other's blocks): words of a
// line, the role tag of an instance, and numbers and errors that name the line.

#include <charconv>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/model/schema.hpp"

namespace sbcorla::text_block {

inline std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

inline const char* roleTag(Role r) { return r == Role::Send ? "send" : r == Role::Receive ? "receive" : "-"; }

/// The line being read, for errors (InputError with the source and line) and numbers.
class LineContext {
 public:
  explicit LineContext(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& message) const { throw InputError(source_, line_, 0, message); }
  void setLine(int line) { line_ = line; }

  template <class T>
  T number(const std::string& w, const char* what) const {
    T value{};
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
    if (ec != std::errc() || p != w.data() + w.size()) fail(fmt::format("{} must be a number, got '{}'", what, w));
    return value;
  }

 private:
  std::string source_;
  int line_ = 0;
};

}  // namespace sbcorla::text_block
