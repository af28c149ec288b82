#pragma once
/// @file coalition_roles.hpp
/// @brief Texts of a coalition template's roles that stores index and searches compare.

#include <string>

#include "sbcorla/chunks/coalition.hpp"

namespace sbcorla {

/// @brief Each role's capability signature (capability.hpp) in role order, '*' before a
/// served role's, joined by ';': the `roles` a CoalitionCandidate carries.
std::string coalitionRolesText(const CoalitionTemplate& c);
/// @brief The template's robot types in role order, joined by ' ': a candidate's `types`.
std::string coalitionTypesText(const CoalitionTemplate& c);
/// @brief Whether every served role gets every type the template gives (a search for a task
/// needs each robot it serves to get all of the task's types).
bool everyServedRoleGetsAll(const CoalitionTemplate& c);

}  // namespace sbcorla
