// PLACEHOLDER: being written; replaced before anything is resolved.
#include <stdexcept>
#include "generators.hpp"
namespace sbcorla::detail {
Problem generateBoxPushing(int, Rng&) { throw std::logic_error("generateBoxPushing: not written yet"); }
}  // namespace sbcorla::detail
