#include "sbcorla/io/input_error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace sbcorla {

namespace {
std::string render(const std::string& file, int line, int column, const std::string& message) {
  std::string out = file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out + ": " + message;
}
}  // namespace

InputError::InputError(std::string file, int line, int column, std::string message)
    : std::runtime_error(render(file, line, column, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(std::move(message)) {}

std::string readInputText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, std::string("cannot read file: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sbcorla
