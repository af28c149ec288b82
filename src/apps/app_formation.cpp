// PLACEHOLDER: being written; replaced before anything is resolved.
#include <stdexcept>
#include "generators.hpp"
namespace sbcorla::detail {
Problem generateFormation(int, Rng&) { throw std::logic_error("generateFormation: not written yet"); }
}  // namespace sbcorla::detail
