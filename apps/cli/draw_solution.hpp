#pragma once
// --dot FILE for solve and check: the DOT text, and an SVG beside it drawn by Graphviz when
// the drawing is small enough for its layout to end in seconds.

#include <cstddef>
#include <string>

#include <CLI/CLI.hpp>

#include "sbcorla/model/task.hpp"
#include "sbcorla/model/team_solution.hpp"

namespace sbcorla::cli {

/// The flags of a drawing: --dot FILE and --svg-max-nodes N.
struct DrawOptions {
  std::string dot;
  std::size_t svgMaxNodes = 0;  // set from kDefaultMaxRenderedNodes by addDrawOptions
};

void addDrawOptions(CLI::App* app, DrawOptions& o);

/// Writes o.dot (atomically) and, within o.svgMaxNodes, the SVG beside it; says on stderr
/// what was written and why an SVG was not.
void drawSolution(const Problem& problem, const TeamSolution& solution, const DrawOptions& o);

}  // namespace sbcorla::cli
