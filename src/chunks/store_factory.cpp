// The factory of learned stores: the registered backends and how a location picks one.

#include "sbcorla/chunks/store_factory.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include "sqlite/sqlite_store.hpp"
#ifdef SBCORLA_WITH_POSTGRESQL
#include "postgres/pg_store.hpp"
#endif

namespace sbcorla {

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// RFC 3986: a letter, then letters, digits, '+', '-' or '.'.
bool isScheme(std::string_view text) {
  if (text.empty() || !std::isalpha(static_cast<unsigned char>(text.front()))) return false;
  return std::all_of(text.begin(), text.end(),
                     [](unsigned char c) { return std::isalnum(c) != 0 || c == '+' || c == '-' || c == '.'; });
}

std::vector<std::string> schemesOf(const StoreBackend& b) {
  std::vector<std::string> out{b.scheme};
  out.insert(out.end(), b.aliases.begin(), b.aliases.end());
  return out;
}

bool opens(const StoreBackend& b, const std::string& scheme) {
  return b.scheme == scheme || std::find(b.aliases.begin(), b.aliases.end(), scheme) != b.aliases.end();
}

class Backends {
 public:
  // SQLite is registered here, not by a static initialiser: the linker drops an object file
  // of a static library that nothing names, and its initialiser with it.
  Backends() {
    all_.push_back(sqliteBackend());
#ifdef SBCORLA_WITH_POSTGRESQL
    StoreBackend pg = postgresBackend();
    pg.aliases = {"postgres"};  // libpq's two spellings of its URIs
    all_.push_back(std::move(pg));
#endif
  }

  void add(StoreBackend backend) {
    if (!isScheme(backend.scheme))
      throw std::invalid_argument("store backend: bad scheme '" + backend.scheme +
                                  "' (a letter, then letters, digits, '+', '-' or '.')");
    if (!backend.open) throw std::invalid_argument("store backend " + backend.scheme + ": no opener");
    backend.scheme = lower(backend.scheme);
    for (std::string& alias : backend.aliases) {
      if (!isScheme(alias))
        throw std::invalid_argument("store backend " + backend.scheme + ": bad alias '" + alias + "'");
      alias = lower(alias);
    }
    const std::lock_guard lock(mutex_);
    for (const StoreBackend& b : all_)
      for (const std::string& name : schemesOf(backend))
        if (opens(b, name)) throw std::invalid_argument("store backend " + name + ": already registered");
    all_.push_back(std::move(backend));
  }

  [[nodiscard]] std::vector<std::string> schemes() const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const StoreBackend& b : all_) out.push_back(b.scheme);
    return out;
  }

  /// The backend of `location` (a copy: registration may go on meanwhile).
  [[nodiscard]] StoreBackend of(const std::string& location) const {
    if (location.empty()) throw std::invalid_argument("store location: empty (a file path or SCHEME:...)");
    const std::size_t colon = location.find(':');
    const std::lock_guard lock(mutex_);
    if (colon != std::string::npos && isScheme(std::string_view(location).substr(0, colon))) {
      const std::string scheme = lower(location.substr(0, colon));
      for (const StoreBackend& b : all_)
        if (opens(b, scheme)) return b;
      if (scheme == "postgresql" || scheme == "postgres")
        throw std::invalid_argument(redactedLocation(location) +
                                    ": this sbcorla was built without PostgreSQL support (SBCORLA_WITH_POSTGRESQL, "
                                    "which needs libpqxx)");
      if (location.compare(colon, 3, "://") == 0) {
        std::string known;
        for (const StoreBackend& b : all_) known += (known.empty() ? "" : ", ") + b.scheme;
        throw std::invalid_argument(redactedLocation(location) + ": no store backend for scheme '" + scheme +
                                    "' (known: " + known + ")");
      }
    }
    return all_.front();  // a path: SQLite's
  }

 private:
  mutable std::mutex mutex_;
  std::vector<StoreBackend> all_;
};

Backends& backends() {
  static Backends all;
  return all;
}

}  // namespace

void registerStoreBackend(StoreBackend backend) { backends().add(std::move(backend)); }

void registerStoreBackend(const std::string& scheme,
                          std::function<std::shared_ptr<LearnedStore>(const std::string&, StoreAccess)> open) {
  StoreBackend b;
  b.scheme = scheme;
  if (open)
    b.open = [open = std::move(open)](const std::string& location, StoreAccess access, const StoreOptions&) {
      return open(location, access);
    };
  registerStoreBackend(std::move(b));
}

std::vector<std::string> storeBackends() { return backends().schemes(); }

std::string storeScheme(const std::string& location) { return backends().of(location).scheme; }

std::shared_ptr<LearnedStore> openStore(const std::string& location, StoreAccess access, const StoreOptions& options) {
  if (!std::isfinite(options.lockTimeoutSeconds) || options.lockTimeoutSeconds < 0)
    throw std::invalid_argument(
        fmt::format("store lock timeout must be finite and >= 0 seconds, got {}", options.lockTimeoutSeconds));
  std::shared_ptr<LearnedStore> store = backends().of(location).open(location, access, options);
  if (!store) throw std::runtime_error(redactedLocation(location) + ": the store backend opened nothing");
  return store;
}

bool storeExists(const std::string& location) {
  const StoreBackend b = backends().of(location);
  if (b.exists) return b.exists(location);
  try {
    return b.open(location, StoreAccess::ReadOnly, StoreOptions{}) != nullptr;
  } catch (const std::runtime_error&) {
    return false;
  }
}

std::optional<std::filesystem::path> storeFile(const std::string& location) {
  const StoreBackend b = backends().of(location);
  return b.file ? b.file(location) : std::nullopt;
}

std::string redactedLocation(const std::string& location) {
  std::string out = location;
  // scheme://user:secret@host...: the secret, between the first ':' after "//" and the '@'
  // that ends the authority.
  if (const std::size_t slashes = out.find("://"); slashes != std::string::npos) {
    const std::size_t from = slashes + 3;
    const std::size_t end = std::min(out.find_first_of("/?#", from), out.size());
    const std::size_t at = out.rfind('@', end == 0 ? 0 : end - 1);
    if (at != std::string::npos && at >= from) {
      const std::size_t colon = out.find(':', from);
      if (colon != std::string::npos && colon < at) out.replace(colon + 1, at - colon - 1, "***");
    }
  }
  // password=secret, as a URI parameter or a keyword of a connection string, up to '&', ' ' or ';'.
  const std::string key = "password=";
  for (std::size_t at = lower(out).find(key); at != std::string::npos; at = lower(out).find(key, at + 1)) {
    const std::size_t from = at + key.size();
    const std::size_t end = std::min(out.find_first_of("& ;", from), out.size());
    out.replace(from, end - from, "***");
  }
  return out;
}

}  // namespace sbcorla
