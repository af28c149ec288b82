// PLACEHOLDER: being written; replaced before anything is resolved.
#include <stdexcept>
#include "generators.hpp"
namespace sbcorla::detail {
Problem generateLimitedResource(int, Rng&) { throw std::logic_error("generateLimitedResource: not written yet"); }
}  // namespace sbcorla::detail
