#include "draw_solution.hpp"

#include <fmt/format.h>

#include "file_plan.hpp"
#include "sbcorla/io/dot_export.hpp"
#include "sbcorla/util/atomic_file.hpp"
#include "validators.hpp"

namespace sbcorla::cli {

void addDrawOptions(CLI::App* app, DrawOptions& o) {
  o.svgMaxNodes = kDefaultMaxRenderedNodes;
  app->add_option("--dot", o.dot, "Also draw the solution: Graphviz DOT, and an SVG beside it when 'dot' is installed");
  app->add_option("--svg-max-nodes", o.svgMaxNodes,
                  "Draw the SVG only for solutions of at most this many nodes (instances and goals); Graphviz's "
                  "layout takes a minute past 7,000. 0: DOT only")
      ->check(nonNegativeInteger())
      ->capture_default_str();
}

void drawSolution(const Problem& problem, const TeamSolution& solution, const DrawOptions& o) {
  writeFileAtomically(o.dot, solutionToDot(problem, solution));
  const std::string svg = svgBeside(o.dot);
  const std::size_t nodes = drawnNodeCount(problem, solution);
  if (nodes > o.svgMaxNodes) {
    fmt::print(stderr,
               "wrote {} (no SVG: the drawing has {} nodes, more than --svg-max-nodes {}; render it with "
               "'sfdp -Tsvg' or raise the limit)\n",
               o.dot, nodes, o.svgMaxNodes);
    return;
  }
  switch (renderDot(o.dot, svg)) {
    case RenderOutcome::Rendered: fmt::print(stderr, "wrote {} and {}\n", o.dot, svg); break;
    case RenderOutcome::GraphvizMissing:
      fmt::print(stderr, "wrote {} (graphviz 'dot' not available: no SVG)\n", o.dot);
      break;
    case RenderOutcome::TimedOut:
      fmt::print(stderr, "wrote {} (no SVG: graphviz 'dot' ran past its time limit and was stopped)\n", o.dot);
      break;
    case RenderOutcome::Failed: fmt::print(stderr, "wrote {} (no SVG: graphviz 'dot' failed on it)\n", o.dot); break;
  }
}

}  // namespace sbcorla::cli
