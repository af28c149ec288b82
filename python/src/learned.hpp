#pragma once
// What the module learns and keeps: a learned store opened by location (the Python
// `Repository`), offline learning into it, the online session and the simulator, bound by
// bindLearned().

#include <memory>

#include <pybind11/pybind11.h>

#include "sbcorla/chunks/learned_store.hpp"

namespace sbcorla::python {

/// A learned store, opened once and shared by the searches given it.
struct PyRepository {
  std::shared_ptr<LearnedStore> store;
  StoreOptions options;  ///< as opened: learn() opens it again for writing with them
  /// As given (store->location() hides a password, which opening it again needs).
  std::string location;
};

/// Adds Repository, learn, OnlineSession and simulate to the module.
void bindLearned(pybind11::module_& m);

}  // namespace sbcorla::python
