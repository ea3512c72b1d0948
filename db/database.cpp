#include "db/database.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include <sqlite3.h>

namespace froth::db {

const std::vector<std::string>& migrations();  // db/schema.cpp

namespace {

[[noreturn]] void fail(sqlite3* connection, const std::string& what) {
  throw DbError(what + ": " + (connection ? sqlite3_errmsg(connection) : "out of memory"));
}

}  // namespace

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Statement::Statement(sqlite3* connection, const std::string& sql) : connection_(connection) {
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(connection, sql.c_str(), static_cast<int>(sql.size()), &statement_, &tail) !=
      SQLITE_OK)
    fail(connection, "SQL error");
  if (!statement_) throw DbError("SQL error: empty statement");
  for (; tail && *tail; ++tail)
    if (*tail != ' ' && *tail != '\n' && *tail != '\t' && *tail != '\r' && *tail != ';') {
      sqlite3_finalize(statement_);
      throw DbError("SQL error: one statement at a time, please");
    }
}

Statement::Statement(Statement&& other) noexcept
    : connection_(other.connection_), statement_(std::exchange(other.statement_, nullptr)) {}

Statement::~Statement() { sqlite3_finalize(statement_); }

Statement& Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (std::isfinite(value))
    sqlite3_bind_double(statement_, index, value);
  else
    sqlite3_bind_null(statement_, index);
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind(int index, std::optional<double> value) {
  return value ? bind(index, *value) : bind_null(index);
}
Statement& Statement::bind(int index, std::optional<std::string> value) {
  return value ? bind(index, *value) : bind_null(index);
}
Statement& Statement::bind_null(int index) {
  sqlite3_bind_null(statement_, index);
  return *this;
}

bool Statement::step() {
  const int code = sqlite3_step(statement_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  fail(connection_, "SQL error");
}
void Statement::run() {
  while (step()) {
  }
}
void Statement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

int Statement::column_count() const { return sqlite3_column_count(statement_); }
std::string Statement::column_name(int column) const { return sqlite3_column_name(statement_, column); }
bool Statement::is_null(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }
std::int64_t Statement::integer(int column) const { return sqlite3_column_int64(statement_, column); }
double Statement::real(int column) const { return sqlite3_column_double(statement_, column); }
std::optional<double> Statement::optional_real(int column) const {
  if (is_null(column)) return std::nullopt;
  return real(column);
}
std::string Statement::text(int column) const {
  const auto* bytes = sqlite3_column_text(statement_, column);
  return bytes ? std::string(reinterpret_cast<const char*>(bytes),
                             static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)))
               : std::string();
}
std::optional<std::string> Statement::optional_text(int column) const {
  if (is_null(column)) return std::nullopt;
  return text(column);
}
Cell Statement::cell(int column) const {
  switch (sqlite3_column_type(statement_, column)) {
    case SQLITE_NULL: return {};
    case SQLITE_BLOB: return {"<blob " + std::to_string(sqlite3_column_bytes(statement_, column)) + " bytes>"};
    case SQLITE_INTEGER:
    case SQLITE_FLOAT: return {text(column), true};
    default: return {text(column)};
  }
}
bool Statement::readonly() const { return sqlite3_stmt_readonly(statement_) != 0; }

Database::Database(const std::filesystem::path& path, OpenMode mode) : mode_(mode) {
  const int flags = mode == OpenMode::read_only ? SQLITE_OPEN_READONLY
                                                : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (mode == OpenMode::read_only && !std::filesystem::exists(path))
    throw DbError("no database at " + path.string());
  if (sqlite3_open_v2(path.c_str(), &connection_, flags, nullptr) != SQLITE_OK) {
    const std::string message = connection_ ? sqlite3_errmsg(connection_) : "out of memory";
    sqlite3_close(connection_);
    throw DbError("cannot open " + path.string() + ": " + message);
  }
  // Readers wait for the driver's short write transactions instead of failing.
  sqlite3_busy_timeout(connection_, 10000);
  try {
    if (mode == OpenMode::read_only) {
      execute("PRAGMA query_only = 1");
      const int version = schema_version();
      if (version == 0) throw DbError(path.string() + " is not a froth database");
      // An older schema is read as it is (db/store.cpp): reading never migrates.
      if (version > current_schema_version())
        throw DbError(path.string() + " has schema version " + std::to_string(version) + ", newer than this froth reads (" +
                      std::to_string(current_schema_version()) + "): use the froth that wrote it, or a newer one");
    } else {
      refuse_foreign_database(path);
      execute("PRAGMA journal_mode = WAL");
      execute("PRAGMA synchronous = NORMAL");
      execute("PRAGMA foreign_keys = ON");
      migrate();
    }
  } catch (...) {
    sqlite3_close(connection_);
    throw;
  }
}

Database::~Database() { sqlite3_close(connection_); }

// Another program's SQLite file is not extended with froth's tables: only an empty file or a froth
// database is opened for writing. (Reading the schema also rejects a file that is not SQLite at all.)
void Database::refuse_foreign_database(const std::filesystem::path& path) const {
  if (schema_version() > 0) return;
  auto tables = prepare("SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name LIMIT 4");
  std::string names;
  while (tables.step()) names += (names.empty() ? "" : ", ") + tables.text(0);
  if (!names.empty())
    throw DbError(path.string() + " is not a froth database (it holds other tables: " + names +
                  "); froth adds its tables only to a new or empty file");
}

void Database::execute(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(connection_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    throw DbError("SQL error: " + text);
  }
}

std::int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(connection_); }

int Database::schema_version() const {
  auto exists = prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  exists.step();
  if (exists.integer(0) == 0) return 0;
  auto version = prepare("SELECT coalesce(max(version), 0) FROM schema_version");
  version.step();
  return static_cast<int>(version.integer(0));
}

void Database::migrate() {
  execute("CREATE TABLE IF NOT EXISTS schema_version (version INTEGER PRIMARY KEY, applied_at REAL NOT NULL)");
  const auto& list = migrations();
  const int have = schema_version();
  if (have > static_cast<int>(list.size()))
    throw DbError("database schema version " + std::to_string(have) +
                  " is newer than this froth understands (" + std::to_string(list.size()) + ")");
  for (int version = have + 1; version <= static_cast<int>(list.size()); ++version) {
    Transaction transaction(*this);
    execute(list[static_cast<std::size_t>(version - 1)]);
    prepare("INSERT INTO schema_version (version, applied_at) VALUES (?, ?)")
        .bind(1, version)
        .bind(2, unix_now())
        .run();
    transaction.commit();
  }
}

Transaction::Transaction(const Database& database) : database_(database) {
  database_.execute("BEGIN IMMEDIATE");
}
Transaction::~Transaction() {
  if (!done_) {
    try {
      database_.execute("ROLLBACK");
    } catch (...) {
    }
  }
}
void Transaction::commit() {
  database_.execute("COMMIT");
  done_ = true;
}

}  // namespace froth::db
