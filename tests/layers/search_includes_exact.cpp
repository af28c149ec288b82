// Compiled with the search layer's include tree: a header of a higher layer (exact) must
// not be found, so this file must fail to compile (tests/CMakeLists.txt expects it to).
#include "sbcorla/exact/exact_solver.hpp"

int layerProbeUp() { return 0; }
