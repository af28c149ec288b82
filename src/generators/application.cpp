#include "sbcorla/generators/application.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <string>

#include "generators.hpp"

namespace sbcorla {

namespace {
constexpr std::array<ApplicationInfo, 4> kApps{{
    {Application::A, "A", "transportation",
     "robots localise themselves by GPS, laser on a map, or with teammates' help"},
    {Application::B, "B", "box-pushing",
     "robots push a box to a goal; each needs direction, box contact and teammates' status"},
    {Application::C, "C", "formation",
     "robot i needs the position of robot i-1, which only it can provide; robot 1 leads"},
    {Application::D, "D", "limited-resource", "only the first h robots can help; the last m robots must be helped"},
}};

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}
}  // namespace

std::span<const ApplicationInfo> applications() { return kApps; }

std::optional<Application> parseApplication(std::string_view text) {
  const std::string t = lower(text);
  for (const auto& a : kApps)
    if (t == lower(a.letter) || t == a.name) return a.app;
  return std::nullopt;
}

const ApplicationInfo& applicationInfo(Application app) { return kApps.at(static_cast<std::size_t>(app)); }

Problem generateApplication(Application app, int robots, std::uint64_t seed) {
  if (robots < 1) throw std::invalid_argument("a team needs at least 1 robot, got " + std::to_string(robots));
  // The application letter is mixed into the stream so that A and B with one seed differ.
  Rng rng(seed * 4 + static_cast<std::uint64_t>(app));
  switch (app) {
    case Application::A: return detail::generateTransport(robots, rng);
    case Application::B: return detail::generateBoxPushing(robots, rng);
    case Application::C: return detail::generateFormation(robots, rng);
    case Application::D: return detail::generateLimitedResource(robots, rng);
  }
  throw std::invalid_argument("unknown application");
}

}  // namespace sbcorla
