#include "sbcorla/util/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sbcorla {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error("cannot write " + path.string() + ": " + why);
}

/// Closes the descriptor on every path out of a write.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  /// Closes now, reporting the error a late write (e.g. NFS, a full disk) gives only here.
  bool close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc == 0;
  }

 private:
  int fd_;
};

/// False (errno set) when a write fails.
bool writeAll(int fd, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

/// The descriptor that /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N name, or -1.
int namedDescriptor(const std::filesystem::path& path) {
  const std::string p = path.lexically_normal().string();
  if (p == "/dev/stdout") return STDOUT_FILENO;
  if (p == "/dev/stderr") return STDERR_FILENO;
  for (const std::string_view prefix : {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/")})
    if (p.starts_with(prefix) && p.size() > prefix.size() && p.size() - prefix.size() < 6 &&
        p.find_first_not_of("0123456789", prefix.size()) == std::string::npos)
      return std::stoi(p.substr(prefix.size()));
  return -1;
}

bool isSpecialSpelling(const std::filesystem::path& path) {
  const std::string p = path.lexically_normal().string();
  return p.starts_with("/dev/") || p.starts_with("/proc/");
}

/// Opens and writes `target` itself (no temporary file, no rename).
void writeDirectly(const std::filesystem::path& target, int flags, std::string_view content,
                   const std::filesystem::path& shown) {
  Fd fd(::open(target.c_str(), flags | O_WRONLY | O_CLOEXEC));
  if (fd.get() < 0) fail(shown, std::strerror(errno));
  if (!writeAll(fd.get(), content) || !fd.close()) fail(shown, std::strerror(errno));
}

std::filesystem::path directoryOf(const std::filesystem::path& p) {
  return p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

std::atomic<unsigned> temporaryCounter{0};

/// The PID in `name` when it reads `.BASE.tmp.PID.N`, else 0.
pid_t writerOf(std::string_view name, std::string_view base) {
  const std::string prefix = "." + std::string(base) + ".tmp.";
  if (!name.starts_with(prefix)) return 0;
  const std::string_view rest = name.substr(prefix.size());
  const std::size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string_view::npos || dot > 9 || dot + 1 == rest.size()) return 0;
  const std::string_view pid = rest.substr(0, dot), n = rest.substr(dot + 1);
  const auto digits = [](std::string_view s) { return s.find_first_not_of("0123456789") == std::string_view::npos; };
  if (!digits(pid) || !digits(n)) return 0;
  return static_cast<pid_t>(std::stol(std::string(pid)));
}

}  // namespace

std::filesystem::path temporaryPathFor(const std::filesystem::path& target) {
  return directoryOf(target) / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                                std::to_string(temporaryCounter.fetch_add(1)));
}

std::size_t removeStaleTemporaries(const std::filesystem::path& target) {
  const std::filesystem::path dir = directoryOf(target);
  const std::string base = target.filename().string();
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return 0;
  std::size_t removed = 0;
  while (const dirent* entry = ::readdir(d)) {
    const pid_t pid = writerOf(entry->d_name, base);
    // A PID that runs (or that we may not signal: another user's) might be writing it now.
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    if (::unlinkat(::dirfd(d), entry->d_name, 0) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

std::filesystem::path resolveSymlinks(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
    if (ec) fail(path, ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  fail(path, "too many levels of symbolic links");
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  // /dev/stdout names whatever the shell connected: resolving it would replace the file a
  // `>` redirection opened, and opening it anew would write at an offset of its own, over
  // what the command prints. Write the descriptor itself, after what stdio holds.
  if (const int fd = namedDescriptor(path); fd >= 0) {
    std::fflush(nullptr);
    if (!writeAll(fd, content)) fail(path, std::strerror(errno));
    return;
  }
  if (isSpecialSpelling(path)) return writeDirectly(path, O_APPEND, content, path);
  const std::filesystem::path target = resolveSymlinks(path);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (!exists && errno != ENOENT) fail(path, std::strerror(errno));
  if (exists && S_ISDIR(st.st_mode)) fail(path, "is a directory");
  if (exists && !S_ISREG(st.st_mode)) return writeDirectly(target, 0, content, path);  // FIFO, device, socket
  // Renaming over a file with other names would split them: write it in place instead.
  if (exists && st.st_nlink > 1) return writeDirectly(target, O_TRUNC, content, path);

  removeStaleTemporaries(target);
  std::filesystem::path tmp;
  int raw = -1;
  for (int attempt = 0; raw < 0 && attempt < 100; ++attempt) {
    tmp = temporaryPathFor(target);
    raw = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);  // the umask applies
    if (raw < 0 && errno != EEXIST) fail(path, std::strerror(errno));
  }
  if (raw < 0) fail(path, "no free temporary name in " + directoryOf(target).string());
  Fd fd(raw);
  const auto discard = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    fail(path, why);
  };
  if (exists) {
    // The new content takes the old file's place: keep its mode, and its owner where allowed.
    if (::fchmod(fd.get(), st.st_mode & 07777) != 0) discard(std::strerror(errno));
    [[maybe_unused]] const int owner = ::fchown(fd.get(), st.st_uid, st.st_gid);
  }
  if (!writeAll(fd.get(), content) || ::fsync(fd.get()) != 0 || !fd.close()) discard(std::strerror(errno));
  if (::rename(tmp.c_str(), target.c_str()) != 0) discard(std::strerror(errno));
}

}  // namespace sbcorla
