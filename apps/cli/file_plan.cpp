#include "file_plan.hpp"
#include "validators.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "sbcorla/io/input_error.hpp"
#include "sbcorla/util/atomic_file.hpp"

namespace sbcorla::cli {

namespace {

constexpr double kDefaultMaxInputMb = 256;
double maxInputMb = kDefaultMaxInputMb;

[[noreturn]] void refuse(const std::string& path, const std::string& message) { throw InputError(path, 0, 0, message); }

bool underDevOrProc(const std::string& path) {
  const std::string p = std::filesystem::path(path).lexically_normal().string();
  return p.starts_with("/dev/") || p.starts_with("/proc/");
}

std::filesystem::path directoryOf(const std::filesystem::path& p) {
  return p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

}  // namespace

void addMaxInputOption(CLI::App& root) {
  maxInputMb = kDefaultMaxInputMb;  // a new parse starts from the default (the fuzz target parses many)
  root.add_option("--max-input-mb", maxInputMb,
                  "Refuse input files (problems, solutions, chunk files) larger than this many MB")
      ->check(positiveFinite())
      ->capture_default_str();
}

std::uint64_t maxInputBytes() { return static_cast<std::uint64_t>(maxInputMb * 1024 * 1024); }

FilePlan& FilePlan::input(std::string_view flag, const std::string& path) {
  if (path.empty()) return *this;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) refuse(path, fmt::format("{}: cannot read: {}", flag, std::strerror(errno)));
  if (!S_ISREG(st.st_mode)) refuse(path, fmt::format("{} must be a regular file, got {}", flag, fileKind(st.st_mode)));
  if (static_cast<std::uint64_t>(st.st_size) > maxInputBytes())
    refuse(path, fmt::format("{} is larger than --max-input-mb {:g}, got {:.1f} MB", flag, maxInputMb,
                             static_cast<double>(st.st_size) / (1024.0 * 1024.0)));
  if (::access(path.c_str(), R_OK) != 0) refuse(path, fmt::format("{}: cannot read: {}", flag, std::strerror(errno)));
  Entry e{std::string(flag), path, st.st_dev, st.st_ino, {}, false};
  refuseClash(e, false);
  inputs_.push_back(std::move(e));
  return *this;
}

FilePlan& FilePlan::output(std::string_view flag, const std::string& path) {
  if (path.empty()) return *this;
  Entry e{std::string(flag), path, 0, 0, {}, false};
  struct stat st {};
  if (underDevOrProc(path)) {
    e.special = true;
    outputs_.push_back(std::move(e));
    return *this;
  }
  std::filesystem::path target;
  try {
    target = resolveSymlinks(path);
  } catch (const std::runtime_error& err) {
    refuse(path, fmt::format("{}: {}", flag, err.what()));
  }
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) refuse(path, fmt::format("{} must name a file, got a directory", flag));
    e.special = !S_ISREG(st.st_mode);
    if (::access(target.c_str(), W_OK) != 0)
      refuse(path, fmt::format("{}: cannot write: {}", flag, std::strerror(errno)));
    e.dev = st.st_dev;
    e.ino = st.st_ino;
  } else {
    const std::filesystem::path dir = directoryOf(target);
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      refuse(path, fmt::format("{}: directory {} does not exist", flag, dir.string()));
    e.dev = st.st_dev;
    e.ino = st.st_ino;
    e.name = target.filename().string();
  }
  // The atomic replacement creates a temporary file beside the target.
  if (!e.special && ::access(directoryOf(target).c_str(), W_OK | X_OK) != 0)
    refuse(path, fmt::format("{}: cannot create files in directory {}: {}", flag, directoryOf(target).string(),
                             std::strerror(errno)));
  if (!e.special) refuseClash(e, true);
  outputs_.push_back(std::move(e));
  return *this;
}

std::vector<std::string> FilePlan::directory(std::string_view flag, const std::string& path) {
  if (path.empty()) refuse(std::string(flag), "must name a directory, got an empty path");
  std::vector<std::string> missing;
  std::filesystem::path dir = std::filesystem::path(path).lexically_normal();
  if (!dir.has_filename() && dir != dir.root_path()) dir = dir.parent_path();  // "a/b/" names a/b
  struct stat st {};
  while (::stat(dir.c_str(), &st) != 0) {
    if (errno != ENOENT || directoryOf(dir) == dir)
      refuse(path, fmt::format("{}: cannot use {}: {}", flag, dir.string(), std::strerror(errno)));
    missing.insert(missing.begin(), dir.string());
    dir = directoryOf(dir);
  }
  if (!S_ISDIR(st.st_mode))
    refuse(path, missing.empty() ? fmt::format("{} must be a directory, got {}", flag,
                                               S_ISREG(st.st_mode) ? "a file" : fileKind(st.st_mode))
                                 : fmt::format("{}: {} is not a directory", flag, dir.string()));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    refuse(path, missing.empty() ? fmt::format("{}: cannot create files in directory {}: {}", flag, dir.string(),
                                               std::strerror(errno))
                                 : fmt::format("{}: cannot create directory {} in {}: {}", flag, missing.front(),
                                               dir.string(), std::strerror(errno)));
  return missing;
}

FilePlan& FilePlan::repository(std::string_view flag, const std::string& path, bool written) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (!written)
      refuse(path,
             fmt::format("{}: no such repository (sbcorla learn, chunks harvest and chunks import create one)", flag));
    return output(flag, path);
  }
  if (!S_ISREG(st.st_mode))
    refuse(path, fmt::format("{} must be a repository file, got {}", flag, fileKind(st.st_mode)));
  if (::access(path.c_str(), R_OK) != 0) refuse(path, fmt::format("{}: cannot read: {}", flag, std::strerror(errno)));
  if (!written) {
    Entry e{std::string(flag), path, st.st_dev, st.st_ino, {}, false};
    refuseClash(e, false);
    inputs_.push_back(std::move(e));
    return *this;
  }
  // SQLite writes the file and its -wal and -shm files beside it.
  if (::access(path.c_str(), W_OK) != 0 || ::access(directoryOf(path).c_str(), W_OK | X_OK) != 0)
    refuse(path, fmt::format("{}: the repository is read-only (this command adds chunks to it)", flag));
  Entry e{std::string(flag), path, st.st_dev, st.st_ino, {}, false};
  refuseClash(e, true);
  outputs_.push_back(std::move(e));
  return *this;
}

void FilePlan::refuseClash(const Entry& e, bool asOutput) const {
  const auto same = [&](const Entry& o) { return !o.special && o.dev == e.dev && o.ino == e.ino && o.name == e.name; };
  for (const Entry& in : inputs_)  // two inputs may be one file
    if (asOutput && same(in))
      refuse(e.path, fmt::format("{} is the {} file; refusing to overwrite an input", e.flag, in.flag));
  for (const Entry& out : outputs_)
    if (same(out))
      refuse(e.path, asOutput ? fmt::format("{} and {} name the same file; give each output its own", out.flag, e.flag)
                              : fmt::format("{} is the {} file; refusing to overwrite an input", out.flag, e.flag));
}

}  // namespace sbcorla::cli

namespace sbcorla::cli {

std::string svgBeside(const std::string& dot) { return std::filesystem::path(dot).replace_extension(".svg").string(); }

}  // namespace sbcorla::cli
