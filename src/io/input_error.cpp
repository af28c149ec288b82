#include "sbcorla/io/input_error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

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

std::string fileKind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string readInputText(const std::filesystem::path& path) {
  // Opened without blocking and checked before any read: a FIFO would wait for a writer,
  // /dev/zero never ends, and a directory reads as an empty file.
  struct Fd {
    int fd;
    ~Fd() {
      if (fd >= 0) ::close(fd);
    }
  } const in{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (in.fd < 0) throw InputError(path.string(), 0, 0, std::string("cannot read file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(in.fd, &st) != 0)
    throw InputError(path.string(), 0, 0, std::string("cannot read file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path.string(), 0, 0, "must be a regular file, got " + fileKind(st.st_mode));
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  std::array<char, 1 << 16> buffer{};
  while (true) {
    const ssize_t n = ::read(in.fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path.string(), 0, 0, std::string("cannot read file: ") + std::strerror(errno));
    if (n == 0) return text;
    text.append(buffer.data(), static_cast<std::size_t>(n));
  }
}

}  // namespace sbcorla
