#include "sbcorla/util/sqlite.hpp"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <optional>
#include <stdexcept>

namespace sbcorla {

namespace {

bool isBusy(int rc) { return (rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED; }

[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what) {
  const std::string message = "sqlite: " + what + ": " + (db ? sqlite3_errmsg(db) : "out of memory");
  if (isBusy(rc)) throw SqliteBusy(message);
  throw std::runtime_error(message);
}

/// Whether no process can be writing `file`: its filesystem is mounted read-only, or the file
/// or its directory has no write permission for anyone (a writer must write the file and
/// create its -wal beside it; root, which ignores permissions, apart).
bool nobodyCanWrite(const std::filesystem::path& file) {
  struct statvfs volume {};
  if (::statvfs(file.c_str(), &volume) == 0 && (volume.f_flag & ST_RDONLY) != 0) return true;
  const auto noWriteBits = [](const std::filesystem::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && (st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0;
  };
  return noWriteBits(file) || noWriteBits(file.has_parent_path() ? file.parent_path() : ".");
}

/// Why `file`, which SQLite could not open read-only in WAL mode (it cannot create the -shm
/// file beside it), must not be read Immutable either; nullopt when it may.
std::optional<std::string> whyNotImmutable(const std::filesystem::path& file) {
  const std::filesystem::path wal = file.string() + "-wal";
  std::error_code ec;
  if (std::filesystem::exists(wal, ec) && std::filesystem::file_size(wal, ec) > 0 && !ec)
    return wal.string() +
           " holds changes not yet in the file, which cannot be read without the -shm file SQLite cannot create "
           "here: open the repository once where it can be written (any command that writes it folds them in), or "
           "copy it with its -wal file to a writable directory";
  if (nobodyCanWrite(file)) return std::nullopt;
  return "SQLite cannot create its -shm file in this directory, and others may be writing the file (it and its "
         "directory can be written by someone), so it cannot be read as unchanging either: make the file or its "
         "directory read-only for everyone (chmod a-w), or copy the repository to a directory you can write";
}

/// A URI naming `file` (absolute, every byte but unreserved ones and '/' escaped) opened
/// immutable.
std::string immutableUri(const std::filesystem::path& file) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const char ch : std::filesystem::absolute(file).string()) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' || c == '-' ||
        c == '.' || c == '_' || c == '~') {
      uri += ch;
    } else {
      uri += '%';
      uri += kHex[c >> 4];
      uri += kHex[c & 0xf];
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

SqliteStatement::SqliteStatement(sqlite3* db, std::string_view sql) : db_(db) {
  if (const int rc = sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr); rc != SQLITE_OK)
    fail(db, rc, "prepare '" + std::string(sql) + "'");
}

SqliteStatement::~SqliteStatement() { sqlite3_finalize(stmt_); }

SqliteStatement& SqliteStatement::bind(int index, std::string_view text) {
  if (const int rc = sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
      rc != SQLITE_OK)
    fail(db_, rc, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, double value) {
  if (const int rc = sqlite3_bind_double(stmt_, index, value); rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int index, std::int64_t value) {
  if (const int rc = sqlite3_bind_int64(stmt_, index, value); rc != SQLITE_OK) fail(db_, rc, "bind");
  return *this;
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, rc, "step");
}

void SqliteStatement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string SqliteStatement::text(int column) const {
  const auto* p = sqlite3_column_text(stmt_, column);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
           : std::string();
}

std::string_view SqliteStatement::textView(int column) const {
  const auto* p = sqlite3_column_text(stmt_, column);
  return p ? std::string_view(reinterpret_cast<const char*>(p),
                              static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
           : std::string_view();
}

double SqliteStatement::real(int column) const { return sqlite3_column_double(stmt_, column); }
std::int64_t SqliteStatement::integer(int column) const { return sqlite3_column_int64(stmt_, column); }
bool SqliteStatement::isNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

SqliteDatabase::SqliteDatabase(const std::filesystem::path& file, int busyTimeoutMs, bool readOnly)
    : SqliteDatabase(file, busyTimeoutMs, readOnly ? SqliteMode::ReadOnly : SqliteMode::ReadWrite) {}

SqliteDatabase::SqliteDatabase(const std::filesystem::path& file, int busyTimeoutMs, SqliteMode mode)
    : busyTimeoutMs_(busyTimeoutMs) {
  std::string why;
  if (mode == SqliteMode::ReadWrite) {
    if (!tryOpen(file.string(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, false, why))
      throw std::runtime_error("sqlite: cannot open " + file.string() + ": " + why);
    return;
  }
  if (mode == SqliteMode::ReadOnly) {
    if (tryOpen(file.string(), SQLITE_OPEN_READONLY, true, why)) return;
    // In WAL mode a reader needs the -shm file: where it cannot be created, a file nobody can
    // be writing is read as immutable (no locks, no -shm).
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw std::runtime_error("sqlite: cannot open " + file.string() + ": " + why);
    if (const auto refused = whyNotImmutable(file))
      throw std::runtime_error("sqlite: cannot open " + file.string() + " read-only (" + why + "): " + *refused);
  }
  if (!tryOpen(immutableUri(file), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, true, why))
    throw std::runtime_error("sqlite: cannot open " + file.string() + " (immutable): " + why);
  immutable_ = true;
}

bool SqliteDatabase::tryOpen(const std::string& name, int flags, bool readOnly, std::string& why) {
  int rc = sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr);
  if (rc == SQLITE_OK) {
    sqlite3_busy_timeout(db_, busyTimeoutMs_);
    // The first statement fails for a file that is not a database, or that cannot be opened.
    rc = sqlite3_exec(
        db_, readOnly ? "SELECT COUNT(*) FROM sqlite_master" : "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL",
        nullptr, nullptr, nullptr);
  }
  if (rc == SQLITE_OK) return true;
  why = db_ ? sqlite3_errmsg(db_) : "out of memory";
  sqlite3_close(db_);  // the destructor does not run for a constructor that throws
  db_ = nullptr;
  if (isBusy(rc)) throw SqliteBusy("sqlite: cannot open " + name + ": " + why);
  // Only a file SQLite could not open (its -shm, a read-only location) is worth another try.
  if ((rc & 0xff) != SQLITE_CANTOPEN && (rc & 0xff) != SQLITE_READONLY && (rc & 0xff) != SQLITE_IOERR)
    throw std::runtime_error("sqlite: cannot open " + name + ": " + why);
  return false;
}

SqliteDatabase::~SqliteDatabase() { sqlite3_close(db_); }

void SqliteDatabase::exec(std::string_view sql) {
  char* err = nullptr;
  if (const int rc = sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, &err); rc != SQLITE_OK) {
    const std::string msg = "sqlite: " + std::string(sql) + ": " + (err ? err : "unknown error");
    sqlite3_free(err);
    if (isBusy(rc)) throw SqliteBusy(msg);
    throw std::runtime_error(msg);
  }
}

int SqliteDatabase::changes() const { return sqlite3_changes(db_); }

std::int64_t SqliteDatabase::lastInsertRowid() const { return sqlite3_last_insert_rowid(db_); }

bool SqliteDatabase::readOnly() const { return sqlite3_db_readonly(db_, "main") == 1; }

SqliteTransaction::SqliteTransaction(SqliteDatabase& db) : db_(db), nested_(sqlite3_get_autocommit(db.handle()) == 0) {
  db_.exec(nested_ ? "SAVEPOINT sbcorla_nested" : "BEGIN IMMEDIATE");
}

SqliteTransaction::~SqliteTransaction() {
  if (!done_) {
    try {
      db_.exec(nested_ ? "ROLLBACK TO sbcorla_nested; RELEASE sbcorla_nested" : "ROLLBACK");
    } catch (...) {  // destructor: nothing more to do
    }
  }
}

void SqliteTransaction::commit() {
  db_.exec(nested_ ? "RELEASE sbcorla_nested" : "COMMIT");
  done_ = true;
}

}  // namespace sbcorla
