#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "db/store.hpp"
#include "sweep/report.hpp"

namespace froth::cli {

Command add_query_command(CLI::App& parent) {
  auto db_path = std::make_shared<std::string>("froth.db");
  auto sql = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("table");
  Command command;
  command.app = parent.add_subcommand(
      "query", "Run one read-only SQL statement on the results database (schema: docs/database.md)");
  command.app->add_option("sql", *sql, "a SELECT (or other read-only) statement")->required();
  command.app->add_option("--db", *db_path, "results database")->capture_default_str();
  command.app->add_option("--format", *format, "table | csv | json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  command.run = [db_path, sql, format] {
    try {
      const db::Database database(*db_path, db::OpenMode::read_only);
      using Format = sweep::QueryWriter::Format;
      sweep::QueryWriter writer(std::cout, *format == "json" ? Format::json : *format == "csv" ? Format::csv : Format::table);
      db::stream_read_only_query(
          database, *sql, [&writer](const std::vector<std::string>& names) { writer.columns(names); },
          [&writer](const std::vector<db::Cell>& cells) { writer.row(cells); });
      writer.finish();
      return exit_ok;
    } catch (const db::WriteRefused& error) {
      std::cerr << "froth query: refused: " << error.what() << " (use sqlite3 for maintenance)\n";
      return exit_invalid_input;
    } catch (const std::exception& error) {
      std::cerr << "froth query: " << error.what() << "\n";
      return exit_invalid_input;
    }
  };
  return command;
}

}  // namespace froth::cli
