// PLACEHOLDER: being written; replaced before anything is resolved.
#include <stdexcept>
#include "generators.hpp"
namespace sbcorla::detail {
Problem generateTransport(int, Rng&) { throw std::logic_error("generateTransport: not written yet"); }
}  // namespace sbcorla::detail
