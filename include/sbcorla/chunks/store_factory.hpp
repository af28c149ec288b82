#pragma once
/// @file store_factory.hpp
/// @brief Opening a learned store (learned_store.hpp) from a location, and the backends that
/// open them. A location is one of:
/// - `sqlite:PATH` or `sqlite:///ABSOLUTE/PATH`: the SQLite backend's file;
/// - `SCHEME:...` (`SCHEME://...` included) where SCHEME is a registered backend's: that
///   backend's location, handed to it whole;
/// - `SCHEME://...` with a scheme no backend registered: rejected (std::invalid_argument
///   listing the known schemes);
/// - anything else: a path, opened by the SQLite backend (so `my:file.db` is a file unless a
///   backend registers `my`).
/// - `postgresql://...` or `postgres://...`: a repository in a PostgreSQL database (the
///   PostgreSQL backend, docs/postgresql.md), when sbcorla was built with it
///   (SBCORLA_WITH_POSTGRESQL); else std::invalid_argument saying so.
/// SQLite is always registered, and PostgreSQL when built (by the factory itself, not by a
/// static initialiser, which a static library's linker would drop). Errors are std::runtime_error (a store that cannot
/// be opened; StoreLocked when another writer held it past the lock timeout) or
/// std::invalid_argument (a location that cannot name one), with the location named as
/// redactedLocation() gives it.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sbcorla/chunks/learned_store.hpp"

namespace sbcorla {

/// @brief How a backend opens the stores of its scheme. Each function gets the location
/// whole, as the caller gave it.
struct StoreBackend {
  std::string scheme;  ///< letters, digits, '+', '-', '.'; first a letter; matched ignoring case
  /// Opens (ReadWrite: creating when missing) the store; throws as the factory documents.
  std::function<std::shared_ptr<LearnedStore>(const std::string& location, StoreAccess access,
                                              const StoreOptions& options)>
      open;
  /// Whether a store exists there (empty: opening it ReadOnly succeeds).
  std::function<bool(const std::string& location)> exists;
  /// The file that holds the store, for a backend that keeps one (empty, or nullopt: none).
  std::function<std::optional<std::filesystem::path>(const std::string& location)> file;
  /// Other schemes it opens too (as `scheme`; storeBackends() lists the backend once, by `scheme`).
  std::vector<std::string> aliases;
};

/// @brief Registers a backend; std::invalid_argument for a bad or already registered scheme
/// or a missing `open`. Thread-safe.
void registerStoreBackend(StoreBackend backend);
/// @brief registerStoreBackend with only an opener, which takes no options.
void registerStoreBackend(const std::string& scheme,
                          std::function<std::shared_ptr<LearnedStore>(const std::string&, StoreAccess)> open);

/// @brief The registered schemes, in registration order ("sqlite" first).
std::vector<std::string> storeBackends();

/// @brief The scheme of the backend that opens `location` ("sqlite" for a path).
std::string storeScheme(const std::string& location);

/// @brief Opens the store at `location`. std::invalid_argument for a negative or non-finite
/// lock timeout.
std::shared_ptr<LearnedStore> openStore(const std::string& location, StoreAccess access = StoreAccess::ReadWrite,
                                        const StoreOptions& options = {});

/// @brief Whether a store exists at `location` (a read needs one; ReadOnly never creates).
bool storeExists(const std::string& location);

/// @brief The file that holds the store at `location`, when its backend keeps one.
std::optional<std::filesystem::path> storeFile(const std::string& location);

/// @brief `location` with any password replaced by `***`: the password of a URI's user
/// information (`scheme://user:secret@host`) and the value of a `password=` parameter.
std::string redactedLocation(const std::string& location);

}  // namespace sbcorla
