#pragma once
/// @file atomic_file.hpp
/// @brief Writing a file so that readers see the old content or the whole new one,
/// never half of it.

#include <filesystem>
#include <string_view>

namespace sbcorla {

/// @brief Writes `content` to a temporary file beside `path`, then renames it over
/// `path`. Throws std::runtime_error naming the file on failure.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace sbcorla
