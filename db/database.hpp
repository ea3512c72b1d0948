#pragma once
// A thin RAII layer over one SQLite connection: statements, transactions, the versioned schema.
// Everything that speaks SQL lives in db/; callers see typed functions (db/store.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace froth::db {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A SQL value as the CLI prints it: text none is NULL; numbers keep their type for JSON output.
struct Cell {
  std::optional<std::string> text;
  bool is_number = false;
};

class Statement {
 public:
  Statement(sqlite3* connection, const std::string& sql);
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept;
  ~Statement();

  // Bind by 1-based index; non-finite doubles and empty optionals bind NULL (NaN is never a number).
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);
  Statement& bind(int index, const char* value) { return bind(index, std::string(value)); }
  Statement& bind(int index, std::optional<double> value);
  Statement& bind(int index, std::optional<std::string> value);
  Statement& bind_null(int index);

  bool step();  // true while a row is available
  void run();   // step to completion
  void reset();

  int column_count() const;
  std::string column_name(int column) const;
  bool is_null(int column) const;
  std::int64_t integer(int column) const;
  double real(int column) const;
  std::optional<double> optional_real(int column) const;
  std::string text(int column) const;
  std::optional<std::string> optional_text(int column) const;
  Cell cell(int column) const;  // any type, as text
  bool readonly() const;

 private:
  sqlite3* connection_ = nullptr;
  sqlite3_stmt* statement_ = nullptr;
};

enum class OpenMode { read_write, read_only };

class Database {
 public:
  // read_write creates the file, enables WAL and migrates to the current schema; read_only requires an
  // existing database and refuses any statement that would write. A database of an older schema is
  // read as it is (never migrated: db/store.cpp reads what later migrations added as its defaults);
  // one of a newer schema is refused.
  Database(const std::filesystem::path& path, OpenMode mode);
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  Statement prepare(const std::string& sql) const { return Statement(connection_, sql); }
  void execute(const std::string& sql) const;  // one or more statements, no results
  std::int64_t last_insert_id() const;
  int schema_version() const;
  OpenMode mode() const { return mode_; }

 private:
  void migrate();
  void refuse_foreign_database(const std::filesystem::path& path) const;
  sqlite3* connection_ = nullptr;
  OpenMode mode_;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back unless committed (an exception leaves the database as it was).
class Transaction {
 public:
  explicit Transaction(const Database& database);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  const Database& database_;
  bool done_ = false;
};

// The schema version a fresh database is migrated to.
int current_schema_version();

// Seconds since the Unix epoch: every *_at column.
double unix_now();

}  // namespace froth::db
