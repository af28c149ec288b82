#pragma once
// The files a command reads and writes, checked before any work starts, so that a bad path
// costs nothing and no output overwrites an input (docs/model.md, "Output files").

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

namespace sbcorla::cli {

/// The input size limit (--max-input-mb), shared by every command.
void addMaxInputOption(CLI::App& root);
[[nodiscard]] std::uint64_t maxInputBytes();

class FilePlan {
 public:
  /// A file the command reads: a regular file, readable, within --max-input-mb. Throws
  /// InputError naming the file.
  FilePlan& input(std::string_view flag, const std::string& path);
  /// A file the command writes: its directory exists and is writable, it is not a directory,
  /// and it is neither an input nor another output (compared by device and inode, so that
  /// two spellings or a link of one file are the same file).
  FilePlan& output(std::string_view flag, const std::string& path);
  /// A directory the command writes into, created with its missing parents when missing:
  /// an existing one must be a writable directory, and so must the nearest existing parent
  /// of a missing one. Returns the directories still to be created, outermost first (none
  /// when it exists), so that a command that fails can remove what it created.
  std::vector<std::string> directory(std::string_view flag, const std::string& path);
  /// A repository the command reads (must exist) or also writes (may be created).
  FilePlan& repository(std::string_view flag, const std::string& path, bool written);

 private:
  struct Entry {
    std::string flag, path;
    dev_t dev = 0;
    ino_t ino = 0;
    std::string name;  // for a file still to be created: its name in the directory (dev, ino)
    bool special = false;
  };
  void refuseClash(const Entry& e, bool asOutput) const;
  std::vector<Entry> inputs_, outputs_;
};

}  // namespace sbcorla::cli

namespace sbcorla::cli {

/// The SVG that --dot FILE also writes (FILE with the extension .svg).
[[nodiscard]] std::string svgBeside(const std::string& dot);

}  // namespace sbcorla::cli
