// Compiled with the search layer's include tree: a header of a lower layer is visible.
#include "sbcorla/model/team.hpp"
#include "sbcorla/search/solver.hpp"

int layerProbeDown() { return 0; }
