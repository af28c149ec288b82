#pragma once
/// @file input_error.hpp
/// @brief The error raised for bad input files: it names the file, the line and the value.

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace sbcorla {

/// @brief A problem or solution file that breaks a rule. `what()` reads
/// "file:line:column: message" (line and column 1-based; 0 when unknown).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, int column, std::string message);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string message_;
};

/// @brief What a file of `mode` is, for messages: "a directory", "a FIFO", "a character
/// device", ... ("a regular file" for one).
[[nodiscard]] std::string fileKind(mode_t mode);

/// @brief The whole content of an input file; throws InputError naming it when it cannot be
/// read or is not a regular file (a directory, a FIFO, a device such as /dev/zero: checked
/// before any read, so that none of them hangs or reads without end).
std::string readInputText(const std::filesystem::path& path);

}  // namespace sbcorla
