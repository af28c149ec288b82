#pragma once
/// @file coalition_text.hpp
/// @brief Coalition templates in the text format of Figure 4.2, as a section after the
/// first-level chunks (chunk_text.hpp skips these blocks, this reader skips those):
///
///     $coalition 0 14 9 4 4 fingerprint 5e0c41d2a1b3f407
///     robot 4 5 r0 4 r1 6 r2 6 r3
///     n0 ps1_gps - 5 r0 -> n1:f1
///     n1 cs_own send 5 r0 -> n2:f1
///     ...
///     n8 cs_other receive 6 r2 -> goal:r2:f1
///     $$
///
/// Header: `$coalition`, number, cost, schemas, robots, robots served, `fingerprint` and its
/// value. `robot`: the number of roles, then each role's type and name (r0, r1, ...). One
/// line per schema instance: number, schema, `-`/`send`/`receive`, robot type, role,
/// optional `about=ROLE`, then its connections `-> nK:TYPE` and goals `-> goal:ROLE:TYPE`.

#include <string>
#include <vector>

#include "sbcorla/chunks/coalition.hpp"

namespace sbcorla {

/// @brief The templates in the text format, numbered from 0.
std::string coalitionsToText(const std::vector<CoalitionTemplate>& templates);

/// @brief The `$coalition` blocks of a text; errors are InputError naming `source` and the
/// line.
std::vector<CoalitionTemplate> coalitionsFromText(const std::string& text, const std::string& source);

}  // namespace sbcorla
