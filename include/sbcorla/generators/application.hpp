#pragma once
/// @file application.hpp
/// @brief The four applications of the dissertation's chapter 5, as seeded generators of
/// heterogeneous teams (documented in docs/applications.md).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "sbcorla/model/task.hpp"

namespace sbcorla {

/// @brief A: multi-robot transportation, B: box pushing, C: formation, D: limited resource.
enum class Application : unsigned char { A, B, C, D };

/// @brief Name and one-line description of each application.
struct ApplicationInfo {
  Application app;
  std::string_view letter;
  std::string_view name;
  std::string_view summary;
};

/// @brief The four applications, in order A-D.
std::span<const ApplicationInfo> applications();
/// @brief Looks up "A".."D" (case-insensitive) or the application's name.
std::optional<Application> parseApplication(std::string_view text);
const ApplicationInfo& applicationInfo(Application app);

/// @brief Generates a team of `robots` robots (A >= 1, B and C >= 2, D >= 3 robots)
/// and its task. Deterministic: the same (app, robots, seed) always gives the same problem
/// on every platform. Throws std::invalid_argument for an unsupported size.
Problem generateApplication(Application app, int robots, std::uint64_t seed);

}  // namespace sbcorla
