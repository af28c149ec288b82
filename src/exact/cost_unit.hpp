#pragma once
// Costs in the applications (and in most hand-written teams) are multiples of a unit (0.5
// in A and C, 0.1 in B and D): then so is every solution's cost, and a lower bound can be
// rounded up to the next multiple. On A at 10 robots that lifts the LP's 40.85 to 41;
// where the Lagrangian bound comes within a unit of the incumbent, the incumbent is proven
// without CBC.

#include "sbcorla/model/team.hpp"

namespace sbcorla::detail {

/// The largest g such that every schema's and sensor's cost is an integer multiple of g
/// (g is a multiple of 1e-6); 0 when some cost is not a multiple of 1e-6 or all are 0.
double costUnit(const Team& team);

/// The smallest multiple of `unit` not below `bound` (less a relative 1e-9 for rounding
/// errors); `bound` when `unit` is 0.
double roundUpToUnit(double bound, double unit);

}  // namespace sbcorla::detail
