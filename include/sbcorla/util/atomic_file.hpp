#pragma once
/// @file atomic_file.hpp
/// @brief Writing an output file so that readers see the old content or the whole new one,
/// never half of it, and so that the file keeps what the user set up around it.

#include <filesystem>
#include <string_view>

namespace sbcorla {

/// @brief Writes `content` to `path`. Throws std::runtime_error naming the file on failure.
///
/// - A regular file (new or existing) is replaced atomically: a temporary file in the
///   same directory, synced, then renamed over it. An existing file keeps its mode (and
///   its owner and group where the user may set them).
/// - A symbolic link is followed: its target is written (atomically, in the target's
///   directory); the link stays a link.
/// - A regular file with other hard links is truncated and written in place, so that every
///   name still shows the new content (this one case is not atomic).
/// - /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N write that descriptor of the
///   process (after flushing stdio), so that the output lands where the command prints.
/// - Special files (FIFOs, devices, sockets) and other paths under /dev/ or /proc/ are
///   opened and written directly, never replaced (/dev/ and /proc/ paths appended to).
/// - A directory is refused.
///
/// Temporary files that an earlier write to the same target left behind when its process
/// was killed are removed first (see removeStaleTemporaries()).
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// @brief A fresh name for a temporary file beside `target` (`.NAME.tmp.PID.N`, in the same
/// directory so that a rename replaces the target atomically). Not created.
[[nodiscard]] std::filesystem::path temporaryPathFor(const std::filesystem::path& target);

/// @brief Removes the temporary files of `target` (named as temporaryPathFor() names them)
/// whose writing process no longer runs: what a write killed with SIGKILL leaves. Those of
/// a live process, possibly writing now, are kept. Returns how many were removed.
std::size_t removeStaleTemporaries(const std::filesystem::path& target);

/// @brief The path that writing `path` writes: symbolic links followed (a dangling link
/// gives its target), relative targets taken from the link's directory.
[[nodiscard]] std::filesystem::path resolveSymlinks(const std::filesystem::path& path);

}  // namespace sbcorla
