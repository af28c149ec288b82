#pragma once
/// @file chunk_text.hpp
/// @brief First-level chunks in the dissertation's text format (Figure 4.2), extended so
/// that nothing is lost: roles instead of robot ids, send/receive roles, partners, the
/// type each connection carries, and the definitions' fingerprint.
///
///     $ 0 11 9 1 f1 6 self fingerprint 5e0c41d2a1b3f407
///     robot 3 6 self 4 helper1 5 helper2
///     n0 cs_other receive 6 self 0 -> out:f1
///     n1 cs_other send 4 helper1 1 about=self -> n0:f2
///     ...
///     $$
///
/// Header: `$`, chunk number, cost, number of schemas, number of outputs (1), output
/// type, type and role of the robot that gets it, `fingerprint` and its value. `robot`:
/// number of robots, then type and role of each. One line per schema instance: its
/// number, schema, `-`/`send`/`receive`, robot type, role, 1 when on a helper, optional
/// `about=ROLE`, then its connections `-> nK:TYPE` (or `-> out:TYPE`, the chunk's output).

#include <string>
#include <vector>

#include "sbcorla/chunks/chunk.hpp"

namespace sbcorla {

/// @brief The chunks in the text format, numbered from 0.
std::string chunksToText(const std::vector<FirstLevelChunk>& chunks);

/// @brief Parses the text format; `source` names the file in errors, which are
/// InputError with the line. Lines outside chunks that are empty or start with '#' are
/// skipped.
std::vector<FirstLevelChunk> chunksFromText(const std::string& text, const std::string& source);

}  // namespace sbcorla
