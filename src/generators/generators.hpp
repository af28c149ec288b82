#pragma once
// The per-application generators behind generateApplication(); each builds a Team with
// its schemas and robots, and the Task, from one seeded Rng.

#include "sbcorla/model/task.hpp"
#include "sbcorla/util/random.hpp"

namespace sbcorla::detail {

Problem generateTransport(int robots, Rng& rng);        // application A
Problem generateBoxPushing(int robots, Rng& rng);       // application B
Problem generateFormation(int robots, Rng& rng);        // application C
Problem generateLimitedResource(int robots, Rng& rng);  // application D

}  // namespace sbcorla::detail
